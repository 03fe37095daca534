// Artificial conductivity alone (Price 2008, J. Comput. Phys. 227, 10040; [artificial_
// conductivity], physics/hydro/forces.cpp) on a contact discontinuity in pressure equilibrium:
// 1D periodic [0, 2), rho = 4 on [0, 1) and 1 on [1, 2) by spacing (equal masses, 200 + 50
// particles), P = 1 everywhere, v = 0, gamma 5/3, so u jumps fourfold (0.375 | 1.5) at x = 1
// and at x = 0 = 2. The same scene as the 1D Sod test (cubic spline, eta 1.2348, viscosity
// alpha 1 beta 2), run to t = 0.2 with and without conductivity alpha_u = 1.
//
// Why it must differ. SPH smooths the density over a kernel while u stays a step, so at t = 0
// P = (gamma-1) rho u has a spurious blip either side of the contact (Price 2008, sec. 2 and
// fig. 1: the "pressure blip" / "wall" at a contact). Without conductivity nothing moves u
// across the contact (du/dt is only P dV work and viscous heating, both tiny at rest), so the
// u step stays sharp (one particle at most between its 10% and 90% levels) and the blip
// persists. Price's conductivity du_i/dt += sum_j m_j alpha_u v_sig^u (u_i - u_j) F_ij / rho_ij
// with v_sig^u = sqrt(|P_i - P_j| / rho_ij) acts exactly where the pressure is out of balance:
// it spreads u over about a kernel support until P is smooth, then switches itself off.
// Asserted (the measured numbers are printed):
//  - without conductivity: u step at most 1 particle wide per contact, blip at t = 0.2 at least
//    half its t = 0 size (nothing removes it);
//  - with conductivity: u spread over at least 3 particles per contact (a kernel support H =
//    2 h = 2.5 sparse spacings: the smoothing Price's fig. 1 shows) and the blip at t = 0.2
//    at most half of the run without conductivity's.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "sph/icgen/test_problems.hpp"
#include "sph/icgen/test_problems_analysis.hpp"
#include "sph/integrator/simulation.hpp"
#include "sph/io/snapshot.hpp"
#include "sph/scene/scene.hpp"
#include "support/stability_checks.hpp"
#include "support/temp_dir.hpp"

namespace {

using namespace sph;

constexpr double kGamma = 5.0 / 3.0;

const char* kScene = R"([run]
t_end = 0.2
dimension = 1
checkpoint_every = 0
[box]
periodic = [2.0, 0.0, 0.0]
[hydro]
kernel = "cubic_spline"
eta = 1.2348
cfl = 0.2
[artificial_viscosity]
alpha = 1.0
beta = 2.0
balsara = false
[materials.0]
gamma = 1.6666666666666667
)";

struct Contact {
  double blip = 0;         ///< max |P / P0 - 1| over the particles
  std::size_t spread = 0;  ///< particles strictly between the u step's 10% and 90% levels
};

Contact measure(const io::Snapshot& s) {
  const auto rho = s.particles.real(Field::density);
  const auto u = s.particles.real(Field::internal_energy);
  const double u_lo = 0.375, u_hi = 1.5, du = u_hi - u_lo;
  Contact c;
  for (std::size_t i = 0; i < s.particles.size(); ++i) {
    c.blip = std::max(c.blip, std::abs((kGamma - 1) * rho[i] * u[i] - 1.0));
    if (u[i] > u_lo + 0.1 * du && u[i] < u_hi - 0.1 * du) ++c.spread;
  }
  return c;
}

struct ContactRun {
  Contact start, end;
};

ContactRun run_contact(bool conductivity) {
  test::TempDir dir;
  std::string text = kScene;
  if (conductivity) text += "[artificial_conductivity]\nalpha_u = 1.0\n";
  scene::Scene scene = scene::parse_scene(text, "contact.toml", dir.path().string());
  scene.run.output_dir = dir.file("out");
  icgen::SodSpec spec;
  spec.dimension = 1;
  spec.resolution = 200;
  spec.gamma = kGamma;
  spec.rho_left = 4.0;
  spec.rho_right = 1.0;
  spec.p_left = spec.p_right = 1.0;
  integrator::RunOptions opt;
  opt.progress = false;
  integrator::run_scene(scene, icgen::make_sod(spec), opt);
  const auto files = test::snapshot_files(scene.run.output_dir);
  ContactRun r;
  r.start = measure(io::read_snapshot(files.front()));
  r.end = measure(io::read_snapshot(files.back()));
  std::printf(
      "contact, conductivity %s: blip |P/P0 - 1| %.4f at t = 0, %.4f at t = 0.2; u "
      "step spread over %zu particles (two contacts) at t = 0.2\n",
      conductivity ? "on " : "off", r.start.blip, r.end.blip, r.end.spread);
  return r;
}

TEST(ConductivityContact, SmoothsTheContactOnlyWhenOn) {
  const ContactRun off = run_contact(false), on = run_contact(true);
  // Two contacts (x = 1 and x = 0 = 2).
  EXPECT_LE(off.end.spread, 2u);
  EXPECT_GT(off.end.blip, 0.5 * off.start.blip);
  EXPECT_GE(on.end.spread, 6u);
  EXPECT_LT(on.end.blip, 0.5 * off.end.blip);
}

}  // namespace
