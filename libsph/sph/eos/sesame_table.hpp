#pragma once
// Tabulated equation of state in SWIFT's SESAME-style text format (SWIFT
// src/equation_of_state/planetary/sesame.h, load_table_SESAME; written by WoMa's
// write_table_SESAME; the format of SWIFT's planetary tables and of the Stewart group's
// ANEOS forsterite / iron / Fe85Si15 releases as SWIFT reads them):
//
//   # header lines, each starting with '#' (12 in current files; any number accepted)
//   version_date                      (YYYYMMDD; optional line, one integer)
//   num_rho  num_T
//   rho[0] ... rho[num_rho-1]         (kg/m^3, strictly increasing)
//   T[0]   ... T[num_T-1]             (K, strictly increasing)
//   u P c s                           one line per (rho, T), rho fastest:
//                                     (rho0,T0) (rho1,T0) ... (rho_last,T0) (rho0,T1) ...
//                                     (J/kg, Pa, m/s, J/K/kg)
//
// SWIFT always drops the first density and temperature (rho = 0, T = 0 in its tables); here a
// first density or temperature is dropped only if it is not positive, so no data is lost.
// Entries must be finite with c >= 0: NaN/inf anywhere or c < 0 (c^2 < 0) is rejected with
// the file, line, (rho, T) index and value. As in SWIFT, u is made non-decreasing in T along
// each density (a lower-T u above a higher-T u is lowered to it) so that it can be searched.
//
// Interpolation (SWIFT's approach): bilinear in (ln rho, ln u). The density index and weight
// come from the density grid; at each of the two bracketing densities the u index and weight
// come from that density's own u(T) column. P, c, T, s are interpolated linearly in those
// weights (not in log P, so that tabulated tensions survive). Second order in the grid step.
//
// Out of the table: queries are clamped to the table's edge, i.e. a density below (above) the
// grid uses the first (last) density; a u below (above) a column uses that column's first
// (last) value. So P, c, T, s stay bounded and finite; `in_table()` says whether a query needed
// clamping. (SWIFT extrapolates linearly above; that can give negative or huge values.)
#include <string>
#include <vector>

namespace sph::eos {

struct SesameTable {
  std::string path;
  long version_date = 0;  ///< 0 when the file has no version line
  int num_rho = 0, num_T = 0;
  std::vector<double> log_rho;  ///< [i_rho]
  std::vector<double> T;        ///< [i_T], K
  // [i_rho * num_T + i_T]
  std::vector<double> log_u, u, P, c, s;

  /// Interpolated values at (rho, u).
  struct Values {
    double P, c, T, s;
  };
  Values interpolate(double rho, double u) const;
  /// P and c only (the hot path: skips T and s).
  void pressure_sound_speed(double rho, double u, double& P_out, double& c_out) const;
  /// True if (rho, u) lies inside the table (no clamping).
  bool in_table(double rho, double u) const;
  /// u(rho, T): bilinear in (ln rho, T) from the table's grid, clamped at the edges.
  double internal_energy(double rho, double T_K) const;
  /// The u range of the column bracketing rho (for root finding along a density).
  void u_range(double rho, double& u_lo, double& u_hi) const;
  double rho_min() const;
  double rho_max() const;
  bool has_entropy() const;
};

/// Read a table file. Throws InputError(path, "line N: ...") on a missing, corrupt or
/// truncated file or on bad entries.
SesameTable read_sesame_table(const std::string& path);

/// Write a table in the same format (12 header lines, version line). Used by tests and by
/// anyone converting an analytic EOS. `u, P, c, s` are indexed [i_rho * num_T + i_T].
void write_sesame_table(const std::string& path, const std::string& material_name,
                        const std::vector<double>& rho, const std::vector<double>& T,
                        const std::vector<double>& u, const std::vector<double>& P,
                        const std::vector<double>& c, const std::vector<double>& s,
                        long version_date = 20220714);

}  // namespace sph::eos
