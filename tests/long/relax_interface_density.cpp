// The core-mantle density jump after `icgen body --relax` (issue 6), standard against interface
// density estimate (physics/hydro/interface.hpp): a two-layer Mars-mass body (iron core 30%,
// granite mantle), SEA-placed and relaxed by relax_body (8 t_dyn, damping 0.5 t_dyn, u held)
// with [hydro] density_estimate = "standard" and = "interface", at 2000 and 5000 particles.
// Printed: per shell of the SEA layout (all but the outermost; relax.hpp states how shells are
// defined), the mean density error of the placed and of the relaxed body, for each estimate.
// Asserted: the relaxed RMS speed criterion (< 1% v_esc) for both, and that the interface
// estimate brings both shells next to the core-mantle boundary closer to the profile than the
// standard one does, and within 1% of it. The relax criterion (issue 6 note, relax.hpp's
// interior shells): every shell more than one kernel support H from the free surface and from
// every layer boundary within 1% of the profile, asserted on the body relaxed with the
// interface estimate (what `icgen body --relax` makes), and at least one such shell must
// exist, so that the check has something to check. Measured: 2/2 at 2000, 4/4 at 5000. Not
// asserted, printed: the standard estimate (0/2 and 3/4: its smoothed core-mantle jump
// squeezes the core, centre +1.5%, ARCHITECTURE.md "Known limits") and the placed, unrelaxed
// body (0/4 at 5000, 12/16 at 50000: SEA's sparse centre reads -14% to -16% before
// settling). The 1% over every shell but the outermost is reported, not asserted: the shells
// just below the surface stay above it with either estimate (measured, interface: worst
// shell +4.3% at 2000 and +3.4% at 5000 particles; a free surface, which the interface
// estimate leaves as the standard one has it).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "sph/core/sfc.hpp"
#include "sph/icgen/body.hpp"
#include "sph/icgen/profile_options.hpp"
#include "sph/icgen/relax.hpp"
#include "sph/kernels/kernel_type.hpp"
#include "sph/physics/hydro/density.hpp"
#include "support/mars_profile.hpp"

namespace {

using namespace sph;
using namespace sph::icgen;

const Profile& mars() {
  return test::mars_profile();
}

void print_shells(const char* what, const ShellQuality& q) {
  std::printf("  %-34s", what);
  for (std::size_t k = 0; k < q.radius.size(); ++k)
    std::printf(" %5.0f:%d:%+6.2f", q.radius[k] / 1e3, q.layer[k], 100 * q.error[k]);
  std::printf(
      "\n  %-34s interior shells (> H from surface and layer boundaries) within 1%%: "
      "%zu/%zu\n",
      "", q.interior_within, q.interior_checked);
}

// The relax criterion: every interior shell within 1% (shell_density_quality was given 0.01).
void expect_interior_within(const ShellQuality& q, const char* what) {
  EXPECT_GE(q.interior_checked, 1u) << what << ": no shell more than H from the boundaries";
  EXPECT_EQ(q.interior_within, q.interior_checked)
      << what << ": an interior shell is more than 1% off the profile";
}

// The two checked shells on either side of the core-mantle boundary: the last of layer 0 and
// the first of layer 1.
std::pair<double, double> cmb_errors(const ShellQuality& q) {
  double inner = 0, outer = 0;
  for (std::size_t k = 0; k < q.layer.size(); ++k) {
    if (q.layer[k] == 0) inner = q.error[k];
    if (q.layer[k] == 1) {
      outer = q.error[k];
      break;
    }
  }
  return {inner, outer};
}

struct Outcome {
  RelaxReport report;
};

Outcome relax(std::size_t n, scene::DensityEstimate estimate) {
  const BodyLayout layout = plan_body_shells(mars(), n);
  BodyOptions bo;
  bo.particles = n;
  Particles body = place_body(mars(), layout, bo);
  RelaxOptions ro;
  ro.progress = false;
  ro.density_estimate = estimate;
  Outcome o;
  o.report = relax_body(body, mars(), layout, ro);
  std::printf("%s", format_relax_report(o.report, ro).c_str());
  return o;
}

void compare(std::size_t n) {
  const Outcome s = relax(n, scene::DensityEstimate::standard);
  const Outcome f = relax(n, scene::DensityEstimate::interface);
  std::printf("N = %zu, shells r km:layer:%% (all but the outermost)\n", n);
  print_shells("placed, standard", s.report.before);
  print_shells("placed, interface", f.report.before);
  print_shells("relaxed standard, standard", s.report.after);
  print_shells("relaxed interface, interface", f.report.after);
  print_shells("relaxed interface, std kernel sum", f.report.after_standard_sum);
  const auto [si, so] = cmb_errors(s.report.after);
  const auto [fi, fo] = cmb_errors(f.report.after);
  std::printf(
      "  CMB shells: standard %+.2f%% / %+.2f%%, interface %+.2f%% / %+.2f%%; worst shell "
      "standard %+.2f%%, interface %+.2f%% (criterion 1%%: %s)\n",
      100 * si, 100 * so, 100 * fi, 100 * fo, 100 * s.report.after.worst_error,
      100 * f.report.after.worst_error, f.report.density_met ? "met" : "NOT met");
  expect_interior_within(f.report.after, "relaxed, interface estimate");
  EXPECT_TRUE(s.report.rms_met);
  EXPECT_TRUE(f.report.rms_met);
  EXPECT_LT(std::abs(fi), std::abs(si));
  EXPECT_LT(std::abs(fo), std::abs(so));
  // The 1% for the two shells at the boundary (measured -0.93% / -0.41% at 2000,
  // -0.93% / +0.10% at 5000; the standard estimate: -7.1% / +11.5%, -6.8% / +10.9%).
  EXPECT_LT(std::abs(fi), 0.01);
  EXPECT_LT(std::abs(fo), 0.01);
}

// The estimates alone, on the placed (unrelaxed) body, whose particles sit at the profile's
// own radii: what each estimate makes of the exact structure.
TEST(RelaxInterfaceDensity, PlacedBody) {
  for (std::size_t n : {5000u, 50000u}) {
    const BodyLayout layout = plan_body_shells(mars(), n);
    BodyOptions bo;
    bo.particles = n;
    const Particles body = place_body(mars(), layout, bo);
    std::printf("N = %zu placed, shells r km:layer:%%\n", n);
    for (auto e : {scene::DensityEstimate::standard, scene::DensityEstimate::interface}) {
      physics::DensityStats st;
      const scene::HydroConfig cfg;
      const Particles p = with_sph_density(body, cfg.eta, e, &st);
      const ShellQuality q =
          shell_density_quality(p, mars(), layout, 0.01, kernels::kernel_gamma(cfg.kernel, 3));
      print_shells(scene::density_estimate_name(e), q);
      std::printf("    interface particles %zu, sweeps %zu, last change %.2e, floored %zu\n",
                  st.interface_particles, st.interface_sweeps, st.interface_change,
                  st.interface_floored);
    }
  }
}

TEST(RelaxInterfaceDensity, TwoThousandParticles) {
  compare(2000);
}
TEST(RelaxInterfaceDensity, FiveThousandParticles) {
  compare(5000);
}

}  // namespace
