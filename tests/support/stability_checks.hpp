#pragma once
// Shared assertions of the stability suite (issue 8, "The stability suite"): every case runs
// to its end and checks
//  - every value of every field finite, in every snapshot the run wrote;
//  - density and internal energy inside stated physical ranges;
//  - the time step never below a stated floor (read from the run's diagnostics.tsv, steps
//    shortened to land on a snapshot time or t_end excluded: those are not the solver's
//    choice);
//  - total energy within a stated bound, |E_tot - E_tot(0)| / (|E_kin| + |E_int| + |E_pot|)(0)
//    over every row of diagnostics.tsv (the run summary's energy_drift is the last row only).
// Each helper returns what it measured, for the test's printed record.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <span>
#include <sstream>
#include <string>
#include <vector>

#include "sph/core/fields.hpp"
#include "sph/core/particles.hpp"
#include "sph/io/snapshot.hpp"

namespace sph::test {

/// One row of diagnostics.tsv (the columns the checks use).
struct DiagnosticsRow {
  long step = 0;
  double time = 0, dt = 0, E_kin = 0, E_int = 0, E_pot = 0, E_tot = 0;
};

inline std::vector<DiagnosticsRow> read_diagnostics(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << "cannot read " << path;
  std::vector<DiagnosticsRow> rows;
  std::string line;
  std::getline(in, line);  // header: step time dt E_kin E_int E_pot E_tot ...
  EXPECT_EQ(line.rfind("step\ttime\tdt\tE_kin\tE_int\tE_pot\tE_tot", 0), 0u) << path;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    DiagnosticsRow r;
    s >> r.step >> r.time >> r.dt >> r.E_kin >> r.E_int >> r.E_pot >> r.E_tot;
    if (s) rows.push_back(r);
  }
  return rows;
}

/// The snapshot files of a run, in order.
inline std::vector<std::string> snapshot_files(const std::string& dir) {
  std::vector<std::string> files;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("snapshot_", 0) == 0 && e.path().extension() == ".h5")
      files.push_back(e.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

/// Every value of every allocated real, vector and tensor field finite, and every pool entry
/// a particle refers to (pool_index_of; unreferenced entries are not values of the run).
/// Returns the number of non-finite values (0 when the check passes); reports the first few.
inline std::size_t expect_all_finite(const io::Snapshot& s, const std::string& where) {
  const Particles& p = s.particles;
  std::size_t bad = 0;
  auto id = [&](std::size_t i) {
    return p.has(Field::particle_id) ? p.integer(Field::particle_id)[i]
                                     : static_cast<std::int64_t>(-1);
  };
  for (Field f : p.fields()) {
    const FieldInfo& fi = info(f);
    if (fi.kind == FieldKind::pool) {
      const PoolIndex ix = pool_index_of(f);
      if (!p.has(ix.first) || !p.has(ix.count)) continue;
      const auto values = p.pool(f);
      const auto first = p.integer(ix.first), count = p.integer(ix.count);
      for (std::size_t i = 0; i < p.size(); ++i)
        for (std::int64_t k = 0; k < count[i]; ++k) {
          const auto j = static_cast<std::size_t>(first[i] + k);
          if (j < values.size() && std::isfinite(values[j])) continue;
          if (++bad <= 5)
            ADD_FAILURE() << where << ": " << fi.name << " flaw " << k << " of particle ID "
                          << id(i) << " is "
                          << (j < values.size() ? std::to_string(values[j]) : "beyond the pool");
        }
      continue;
    }
    for (int c = 0; c < component_count(fi.kind); ++c) {
      const std::span<const double> values = p.component(f, c);
      for (std::size_t i = 0; i < values.size(); ++i)
        if (!std::isfinite(values[i])) {
          if (++bad <= 5)
            ADD_FAILURE() << where << ": " << fi.name << "[" << c << "] of particle ID " << id(i)
                          << " is " << values[i];
        }
    }
  }
  return bad;
}

struct Range {
  double lo = 0, hi = 0;
};

/// The measured range of a real field.
inline Range field_range(const io::Snapshot& s, Field f) {
  Range r{std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  for (double x : s.particles.real(f)) {
    r.lo = std::min(r.lo, x);
    r.hi = std::max(r.hi, x);
  }
  return r;
}

/// Density and internal energy inside [rho_lo, rho_hi] and [u_lo, u_hi] in snapshot `s`.
inline void expect_in_ranges(const io::Snapshot& s, const std::string& where, Range rho_allowed,
                             Range u_allowed) {
  const Range rho = field_range(s, Field::density);
  const Range u = field_range(s, Field::internal_energy);
  EXPECT_GE(rho.lo, rho_allowed.lo) << where << ": density below its physical range";
  EXPECT_LE(rho.hi, rho_allowed.hi) << where << ": density above its physical range";
  EXPECT_GE(u.lo, u_allowed.lo) << where << ": internal energy below its physical range";
  EXPECT_LE(u.hi, u_allowed.hi) << where << ": internal energy above its physical range";
}

/// What the whole-run checks measured.
struct RunRecord {
  std::size_t snapshots = 0;
  Range rho{std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  Range u{std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  double dt_min = std::numeric_limits<double>::infinity();  ///< smallest chosen step
  double energy_error = 0;  ///< max over rows of |E_tot - E_tot(0)| / (|E_kin|+|E_int|+|E_pot|)(0)
  long steps = 0;
  double t_last = 0;
};

/// The smallest step of a run that was the solver's choice: rows whose step ends on a multiple
/// of `snapshot_every` (> 0) or on `t_end` are left out (the step was cut to land there).
inline double chosen_dt_min(const std::vector<DiagnosticsRow>& rows, double snapshot_every,
                            double t_end) {
  double m = std::numeric_limits<double>::infinity();
  for (std::size_t k = 1; k < rows.size(); ++k) {
    const double t = rows[k].time;
    const double tol = 1e-12 * std::max(t_end, 1e-300);
    if (std::abs(t - t_end) <= tol) continue;
    if (snapshot_every > 0) {
      const double q = std::round(t / snapshot_every) * snapshot_every;
      if (std::abs(t - q) <= tol) continue;
    }
    m = std::min(m, rows[k].dt);
  }
  return m;
}

/// The relative total-energy error of every row against row 0.
inline double energy_error(const std::vector<DiagnosticsRow>& rows) {
  if (rows.empty()) return std::numeric_limits<double>::infinity();
  const DiagnosticsRow& r0 = rows.front();
  const double scale = std::abs(r0.E_kin) + std::abs(r0.E_int) + std::abs(r0.E_pot);
  double worst = 0;
  for (const auto& r : rows) worst = std::max(worst, std::abs(r.E_tot - r0.E_tot) / scale);
  return worst;
}

/// energy_error() over a finished run's output folder (its diagnostics.tsv: every step).
inline double run_energy_error(const std::string& out_dir) {
  return energy_error(read_diagnostics(out_dir + "/diagnostics.tsv"));
}

/// The bounds a case states (each with its reason in the test).
struct StabilityBounds {
  Range rho;                             ///< allowed density range, kg/m^3 (or code units)
  Range u;                               ///< allowed internal energy range
  double dt_floor = 0;                   ///< no chosen step below this
  double energy_bound = 0;               ///< on energy_error()
  double snapshot_every = 0, t_end = 0;  ///< the scene's, to tell cut steps from chosen ones
};

/// All the shared checks over a finished run's output folder: every snapshot finite and in
/// range, the last one at t_end, every chosen step above the floor, energy within the bound.
inline RunRecord check_run(const std::string& out_dir, const StabilityBounds& b) {
  RunRecord rec;
  const auto files = snapshot_files(out_dir);
  EXPECT_GE(files.size(), 2u) << out_dir << ": expected the initial and the final snapshot";
  for (const auto& f : files) {
    const io::Snapshot s = io::read_snapshot(f);
    EXPECT_EQ(expect_all_finite(s, f), 0u);
    expect_in_ranges(s, f, b.rho, b.u);
    const Range rho = field_range(s, Field::density), u = field_range(s, Field::internal_energy);
    rec.rho = {std::min(rec.rho.lo, rho.lo), std::max(rec.rho.hi, rho.hi)};
    rec.u = {std::min(rec.u.lo, u.lo), std::max(rec.u.hi, u.hi)};
    rec.t_last = s.header.time;
    ++rec.snapshots;
  }
  EXPECT_NEAR(rec.t_last, b.t_end, 1e-9 * b.t_end) << out_dir << ": the run did not reach t_end";
  const auto rows = read_diagnostics(out_dir + "/diagnostics.tsv");
  EXPECT_GE(rows.size(), 2u);
  if (!rows.empty()) rec.steps = rows.back().step;
  rec.dt_min = chosen_dt_min(rows, b.snapshot_every, b.t_end);
  EXPECT_GE(rec.dt_min, b.dt_floor) << out_dir << ": the time step fell below the stated floor";
  rec.energy_error = energy_error(rows);
  EXPECT_LE(rec.energy_error, b.energy_bound) << out_dir << ": total energy outside the bound";
  return rec;
}

/// Fraction of particles whose nearest neighbour is closer than `distance` (brute force, for
/// the suite's small particle numbers; `box` > 0 per axis: periodic minimum image).
inline double close_pair_fraction(const Particles& p, double distance,
                                  const std::array<double, 3>& box = {0, 0, 0}) {
  const auto x = p.vec(Field::position);
  const std::size_t n = p.size();
  const double d2 = distance * distance;
  std::size_t close = 0;
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < n; ++j) {
      if (j == i) continue;
      double r2 = 0;
      for (int c = 0; c < 3; ++c) {
        double d = x[c][i] - x[c][j];
        if (box[c] > 0) d -= box[c] * std::round(d / box[c]);
        r2 += d * d;
      }
      if (r2 < d2) {
        ++close;
        break;
      }
    }
  }
  return n > 0 ? static_cast<double>(close) / static_cast<double>(n) : 0;
}

/// Initial conditions from points: equal masses `mass`, h = `h`, u = `u`, material
/// `material`, at rest, IDs 1..N (the fields run_scene needs).
inline io::Snapshot make_points(const std::vector<std::array<double, 3>>& pts, double mass,
                                double h, double u, std::int64_t material) {
  io::Snapshot s;
  Particles& p = s.particles;
  p.resize(pts.size());
  for (Field f : {Field::position, Field::velocity, Field::mass, Field::smoothing_length,
                  Field::internal_energy, Field::particle_id, Field::material_id})
    p.require(f);
  auto x = p.vec(Field::position);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    x.x[i] = pts[i][0];
    x.y[i] = pts[i][1];
    x.z[i] = pts[i][2];
    p.real(Field::mass)[i] = mass;
    p.real(Field::smoothing_length)[i] = h;
    p.real(Field::internal_energy)[i] = u;
    p.integer(Field::particle_id)[i] = static_cast<std::int64_t>(i + 1);
    p.integer(Field::material_id)[i] = material;
  }
  s.header.dimension = 3;
  return s;
}

}  // namespace sph::test
