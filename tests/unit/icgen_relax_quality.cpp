// The relax report's shell densities (relax.hpp, shell_density_quality): the older count over
// every shell of the SEA layout but the outermost, and the relax criterion over the interior
// shells only (more than H from the surface and the layer boundaries), the others listed apart
// by zone; each particle is compared with its own material's profile; the worst shell is the
// largest |mean error| among those counted. Checked on a placed Mars-mass
// body (iron 30%, granite) whose densities are set here to the profile's times known per-shell
// factors.
#include <gtest/gtest.h>

#include <cmath>

#include "sph/icgen/body.hpp"
#include "sph/icgen/profile_options.hpp"
#include "sph/icgen/relax.hpp"
#include "support/mars_profile.hpp"

namespace {

using namespace sph;
using namespace sph::icgen;

struct Body {
  Profile profile;
  BodyLayout layout;
  Particles parts;
};

Body make() {
  Body b;
  b.profile = test::mars_profile();
  b.layout = plan_body_shells(b.profile, 5000);
  BodyOptions bo;
  bo.particles = 5000;
  b.parts = place_body(b.profile, b.layout, bo);
  return b;
}

// Density of every particle of shell s = the profile's (own layer, own radius) * (1 + err[s]).
void set_densities(Body& b, const std::vector<double>& err) {
  const auto x = std::as_const(b.parts).vec(Field::position);
  auto rho = b.parts.real(Field::density);
  for (std::size_t s = 0; s < b.layout.shells.size(); ++s) {
    const BodyShell& sh = b.layout.shells[s];
    for (std::size_t i = sh.first; i < sh.first + sh.count; ++i) {
      const double r = std::sqrt(x.x[i] * x.x[i] + x.y[i] * x.y[i] + x.z[i] * x.z[i]);
      rho[i] = b.profile.at(r, sh.layer).rho * (1 + err[s]);
    }
  }
}

TEST(RelaxQuality, EveryShellButTheOutermostIsChecked) {
  Body b = make();
  const std::size_t ns = b.layout.shells.size();
  ASSERT_GT(ns, 4u);
  std::size_t cmb = 0;  // the last shell of the core
  while (b.layout.shells[cmb + 1].layer == 0) ++cmb;
  std::vector<double> err(ns, 0.0);
  err[ns - 1] = 0.5;    // the outermost: not checked
  err[cmb] = -0.02;     // next to the core-mantle boundary: checked like any other
  err[ns - 2] = 0.011;  // next to the surface: checked
  set_densities(b, err);
  const ShellQuality q = shell_density_quality(b.parts, b.profile, b.layout, 0.01, 1.897);
  EXPECT_EQ(q.shells_checked, ns - 1);
  EXPECT_EQ(q.shells_within, ns - 3);
  EXPECT_NEAR(q.worst_error, -0.02, 1e-4);
  EXPECT_EQ(q.worst_layer, 0);
  ASSERT_EQ(q.error.size(), ns);  // every shell listed, the outermost too
  EXPECT_NEAR(q.error[ns - 1], 0.5, 1e-4);
  EXPECT_NEAR(q.error[ns - 2], 0.011, 1e-4);
  // Only the outermost off: the criterion holds.
  std::vector<double> only_outer(ns, 0.0);
  only_outer[ns - 1] = 0.5;
  set_densities(b, only_outer);
  const ShellQuality q2 = shell_density_quality(b.parts, b.profile, b.layout, 0.01, 1.897);
  EXPECT_EQ(q2.shells_within, q2.shells_checked);
  EXPECT_LT(std::abs(q2.worst_error), 1e-4);
}

TEST(RelaxQuality, TheCriterionCountsInteriorShellsOnly) {
  Body b = make();
  const std::size_t ns = b.layout.shells.size();
  const double gamma = 1.897;  // Wendland C2 in 3D: H = 1.897 h
  ShellQuality q0 = shell_density_quality(b.parts, b.profile, b.layout, 0.01, gamma);
  ASSERT_EQ(q0.zone.size(), ns);
  EXPECT_EQ(q0.zone[ns - 1], ShellZone::near_surface);
  std::size_t interior = ns, boundary = ns, surface = ns;
  for (std::size_t s = 0; s < ns; ++s) {
    if (q0.zone[s] == ShellZone::interior && interior == ns) interior = s;
    if (q0.zone[s] == ShellZone::near_boundary && boundary == ns) boundary = s;
    if (q0.zone[s] == ShellZone::near_surface && surface == ns) surface = s;
  }
  ASSERT_LT(interior, ns);
  ASSERT_LT(boundary, ns);
  ASSERT_LT(surface, ns - 1);  // at least two shells within H of the surface at 5000 particles
  // Surface and boundary shells off by 5%: the criterion still holds, the old count does not.
  std::vector<double> err(ns, 0.0);
  err[surface] = 0.05;
  err[boundary] = -0.05;
  set_densities(b, err);
  const ShellQuality q1 = shell_density_quality(b.parts, b.profile, b.layout, 0.01, gamma);
  EXPECT_TRUE(q1.interior_met());
  EXPECT_LT(q1.shells_within, q1.shells_checked);
  EXPECT_LT(std::abs(q1.interior_worst_error), 1e-4);
  // One interior shell off by 1.5%: the criterion fails and names it.
  err[interior] = 0.015;
  set_densities(b, err);
  const ShellQuality q2 = shell_density_quality(b.parts, b.profile, b.layout, 0.01, gamma);
  EXPECT_FALSE(q2.interior_met());
  EXPECT_EQ(q2.interior_within + 1, q2.interior_checked);
  EXPECT_NEAR(q2.interior_worst_error, 0.015, 1e-4);
  EXPECT_EQ(q2.interior_worst_layer, b.layout.shells[interior].layer);
}

}  // namespace
