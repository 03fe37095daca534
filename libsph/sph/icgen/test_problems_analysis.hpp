#pragma once
// Measurements of the verification problems against their exact solutions (used by the
// validation tests and usable from programs): L1 density error of a shock tube along x, the
// star-region pressure and the shock position; radial profiles for Sedov and Noh.
#include <cstddef>
#include <string>
#include <vector>

#include "sph/analysis/exact/riemann.hpp"
#include "sph/analysis/exact/sedov.hpp"
#include "sph/io/snapshot.hpp"

namespace sph::icgen {

struct ShockTubeWindow {
  double x0 = 1.0;       ///< diaphragm position
  double x_lo = 0.5;     ///< compared region [x_lo, x_hi] (clear of the mirrored tube)
  double x_hi = 1.5;
};

/// L1 density error, volume-weighted: sum_i V_i |rho_i - rho_exact(x_i)| / sum_i V_i with
/// V_i = m_i / rho_i over the particles in the window (1D: this is the L1 norm per unit
/// length). Needs the density field.
double shock_tube_l1_density(const io::Snapshot& s, const exact::RiemannSolution& exact,
                             const ShockTubeWindow& w);

/// The same with the density averaged in `bins` equal bins along x (for 3D tubes): mean over
/// bins of |<rho>_bin - <rho_exact>_bin|, the exact mean sampled at the bin's particles.
double shock_tube_l1_density_binned(const io::Snapshot& s, const exact::RiemannSolution& exact,
                                    const ShockTubeWindow& w, std::size_t bins);

/// Mean pressure of the particles with (x - x0)/t inside the star region, shrunk by `margin`
/// (in x) from the rarefaction tail and the shock. P = (gamma-1) rho u.
double shock_tube_star_pressure(const io::Snapshot& s, const exact::RiemannSolution& exact,
                                const ShockTubeWindow& w, double gamma, double margin);

/// Shock position: the largest x in the window where the binned density (bin width `dx`)
/// still exceeds (rho*_R + rho_R)/2, interpolated linearly.
double shock_tube_shock_position(const io::Snapshot& s, const exact::RiemannSolution& exact,
                                 const ShockTubeWindow& w, double dx);

struct RadialBin {
  double r = 0;      ///< bin centre
  double rho = 0;    ///< mean particle density in the bin
  std::size_t count = 0;
};
/// Mean density in `bins` shells of [0, r_max] about `centre`.
std::vector<RadialBin> radial_density(const io::Snapshot& s, const double centre[3], double r_max,
                                      std::size_t bins);

}  // namespace sph::icgen

namespace sph::icgen {
/// Shock radius of a blast from the density-weighted mean radius of the compressed shell:
/// <r> = sum rho_i r_i / sum rho_i over particles with rho_i > threshold (equal masses: a
/// particle sum samples mass, so <r> = int rho^2 r dV / int rho^2 dV), divided by the same
/// statistic of the exact similarity solution (0.969 R for gamma 5/3, threshold 1.5 rho0), so
/// that it estimates R itself. Robust to the lattice noise that makes the peak of a radial
/// profile jump by a shell spacing.
struct BlastRadius {
  double raw_mean = 0;   ///< <r> of the particles
  double exact_mean = 0; ///< <r> of the exact solution, same weighting and threshold
  double radius = 0;     ///< raw_mean * R_exact / exact_mean
};
BlastRadius blast_radius(const io::Snapshot& s, const double centre[3],
                         const exact::SedovTaylor& exact, double rho0, double threshold);

/// The snapshot_NNNN.h5 with the highest index in `dir` (the end state of a run).
io::Snapshot last_snapshot(const std::string& dir);
}  // namespace sph::icgen
