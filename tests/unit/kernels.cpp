// Unit tests of the SPH kernels (sph/kernels): normalisation, the D&A h = 2 sigma convention,
// derivatives, compact support, neighbour numbers, names and dispatch.
#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "sph/core/error.hpp"
#include "sph/kernels/kernels.hpp"

namespace {

using namespace sph::kernels;

// Surface of the unit sphere in dim dimensions: 2, 2 pi, 4 pi.
double sphere_surface(int dim) {
  return dim == 1 ? 2.0 : dim == 2 ? 2.0 * std::numbers::pi : 4.0 * std::numbers::pi;
}

// Int_0^H S_d r^(d-1+p) W(r, h) dr by GSL's adaptive qags (breakpoint at H/2 for the cubic
// spline's kink handled by splitting the range).
template <class K>
double radial_moment(double h, int p) {
  struct Ctx {
    double h;
    int p;
  } ctx{h, p};
  gsl_function fn;
  fn.function = [](double r, void* v) {
    const auto* c = static_cast<const Ctx*>(v);
    return sphere_surface(K::dim) * std::pow(r, K::dim - 1 + c->p) * kernel_W<K>(r, c->h);
  };
  fn.params = &ctx;
  gsl_integration_workspace* ws = gsl_integration_workspace_alloc(1000);
  const double H = support_radius<K>(h);
  double total = 0.0;
  for (auto [a, b] : {std::pair{0.0, 0.5 * H}, std::pair{0.5 * H, H}}) {
    double result = 0.0, abserr = 0.0;
    const int status = gsl_integration_qags(&fn, a, b, 0.0, 1e-13, 1000, ws, &result, &abserr);
    EXPECT_EQ(status, GSL_SUCCESS);
    total += result;
  }
  gsl_integration_workspace_free(ws);
  return total;
}

// Runs body(K{}) for every kernel in every dimension.
template <class Body>
void for_all_kernels(Body&& body) {
  for (int dim = 1; dim <= 3; ++dim) {
    for (KernelType t : all_kernel_types) {
      with_kernel(t, dim, [&](auto k) { body(k); });
    }
  }
}

template <class K>
std::string label() {
  return std::string(kernel_name(K::type)) + " " + std::to_string(K::dim) + "D";
}

// Sample radii in units of H, avoiding the cubic spline's knot at 1/2 (f'' jumps there, so
// central differences straddling it are only first order).
const std::vector<double> kQs = {0.0, 0.013, 0.1, 0.23, 0.37, 0.49, 0.51, 0.62, 0.75, 0.88, 0.97};

TEST(Kernels, NormalisedToOne) {
  // Tolerance 1e-11: qags is asked for 1e-13 relative; the closed-form C_d are exact to
  // double rounding (Gaussian's to 20 digits from mpmath).
  for_all_kernels([](auto k) {
    using K = decltype(k);
    for (double h : {0.37, 1.0, 2.5e3}) {
      EXPECT_NEAR(radial_moment<K>(h, 0), 1.0, 1e-11) << label<K>() << " h=" << h;
    }
  });
}

TEST(Kernels, GammaIsSupportOverTwoSigma) {
  // Dehnen & Aly (2012) sec. 2.1: h = 2 sigma, sigma^2 = (1/d) Int r^2 W. So H/(2 sigma) must
  // reproduce K::gamma: exactly (1e-11) for the polynomial kernels; for the truncated,
  // edge-shifted Gaussian 2 sigma = h to 5e-5 (the truncation removes < 1e-5 of the mass at
  // r = 3h; mpmath gives H/(2 sigma) = 3.0000094, 3.0000222, 3.0000486 in 1, 2, 3D).
  for_all_kernels([](auto k) {
    using K = decltype(k);
    const double h = 1.3;
    const double sigma = std::sqrt(radial_moment<K>(h, 2) / K::dim);
    const double tol = K::type == KernelType::gaussian ? 5e-5 : 1e-11;
    EXPECT_NEAR(support_radius<K>(h) / (2.0 * sigma), K::gamma, tol * K::gamma) << label<K>();
  });
}

TEST(Kernels, SwiftGammaValues) {
  // SWIFT's kernel_hydro.h (from D&A 2012 Table 1), printed to 6 decimals (3D also in
  // VALIDATION.md): agreement to 5e-7, except SWIFT's 2D Wendland C6 2.415230 (exact
  // sqrt(210)/6 = 2.4152295, so 1e-6) and 2D C4 (below).
  EXPECT_NEAR(CubicSpline<3>::gamma, 1.825742, 5e-7);
  EXPECT_NEAR(WendlandC2<3>::gamma, 1.936492, 5e-7);
  EXPECT_NEAR(WendlandC4<3>::gamma, 2.207940, 5e-7);
  EXPECT_NEAR(WendlandC6<3>::gamma, 2.449490, 5e-7);
  EXPECT_NEAR(CubicSpline<2>::gamma, 1.778002, 5e-7);
  EXPECT_NEAR(CubicSpline<1>::gamma, 1.732051, 5e-7);
  EXPECT_NEAR(WendlandC2<2>::gamma, 1.897367, 5e-7);
  EXPECT_NEAR(WendlandC6<2>::gamma, 2.415230, 1e-6);
  // SWIFT prints 2.171239; the exact value of the definition is sqrt(231)/7 = 2.17124059.
  EXPECT_NEAR(WendlandC4<2>::gamma, std::sqrt(231.0) / 7.0, 1e-15);
}

TEST(Kernels, GradientMatchesCentralDifferences) {
  // Step d = 1e-5 H: truncation error ~ d^2 |W'''| / 6 ~ 1e-10 of max|W|/H, rounding
  // ~ 1e-16 / d ~ 1e-11; tolerance 1e-7 of max |dW/dr| (~ W(0)/H).
  for_all_kernels([](auto k) {
    using K = decltype(k);
    const double h = 0.8;
    const double H = support_radius<K>(h);
    const double d = 1e-5 * H;
    const double scale = kernel_W0<K>(h) / H;
    for (double qq : kQs) {
      if (qq == 0.0) continue;
      const double r = qq * H;
      const double fd = (kernel_W<K>(r + d, h) - kernel_W<K>(r - d, h)) / (2.0 * d);
      EXPECT_NEAR(kernel_dWdr<K>(r, h), fd, 1e-7 * scale) << label<K>() << " q=" << qq;
    }
    EXPECT_EQ(kernel_dWdr<K>(0.0, h), 0.0) << label<K>();
  });
}

TEST(Kernels, DhDerivativeMatchesCentralDifferencesAndIdentity) {
  // FD in h with step 1e-5 h (same error budget as the gradient: tolerance 1e-7 of W(0)/h).
  // Identity dW/dh = -(d W + r dW/dr)/h (W = h^-d w(r/h)) to 1e-13 relative.
  for_all_kernels([](auto k) {
    using K = decltype(k);
    const double h = 1.7;
    const double H = support_radius<K>(h);
    const double dh = 1e-5 * h;
    const double scale = kernel_W0<K>(h) / h;
    for (double qq : kQs) {
      const double r = qq * H;
      const double fd = (kernel_W<K>(r, h + dh) - kernel_W<K>(r, h - dh)) / (2.0 * dh);
      const double dWdh = kernel_dWdh<K>(r, h);
      EXPECT_NEAR(dWdh, fd, 1e-7 * scale) << label<K>() << " q=" << qq;
      const double ident = -(K::dim * kernel_W<K>(r, h) + r * kernel_dWdr<K>(r, h)) / h;
      EXPECT_NEAR(dWdh, ident, 1e-13 * scale) << label<K>() << " q=" << qq;
      // The combined evaluation agrees with the separate ones.
      const KernelValue v = kernel_eval<K>(r, h);
      EXPECT_NEAR(v.W, kernel_W<K>(r, h), 1e-14 * kernel_W0<K>(h));
      EXPECT_NEAR(v.dWdr, kernel_dWdr<K>(r, h), 1e-14 * kernel_W0<K>(h) / H);
      EXPECT_NEAR(v.dWdh, dWdh, 1e-14 * scale);
    }
  });
}

TEST(Kernels, CompactSupportAndContinuityAtEdge) {
  // W and dW/dr go continuously to 0 at q = 1: at q = 1 - 1e-4 both are below 1e-6 of their
  // scale (every shape vanishes at least as (1-q)^2 in f and (1-q) in f'); exactly 0
  // beyond q = 1 (1 + 1e-12).
  for_all_kernels([](auto k) {
    using K = decltype(k);
    const double h = 0.9;
    const double H = support_radius<K>(h);
    const double W0 = kernel_W0<K>(h);
    EXPECT_LT(std::abs(kernel_W<K>((1.0 - 1e-4) * H, h)), 1e-6 * W0) << label<K>();
    EXPECT_LT(std::abs(kernel_dWdr<K>((1.0 - 1e-4) * H, h)), 1e-6 * W0 / H) << label<K>();
    // At r = H itself r/H may round to 1 - 1 ulp, where W ~ (1e-16)^2 W(0): "zero" to 1e-30.
    EXPECT_LT(std::abs(kernel_W<K>(H, h)), 1e-30 * W0) << label<K>();
    EXPECT_LT(std::abs(kernel_dWdr<K>(H, h)), 1e-15 * W0 / H) << label<K>();
    for (double qq : {1.0 + 1e-12, 1.3, 10.0}) {
      EXPECT_EQ(kernel_W<K>(qq * H, h), 0.0) << label<K>() << " q=" << qq;
      EXPECT_EQ(kernel_dWdr<K>(qq * H, h), 0.0) << label<K>() << " q=" << qq;
      EXPECT_EQ(kernel_dWdh<K>(qq * H, h), 0.0) << label<K>() << " q=" << qq;
    }
    // Positive and monotonically decreasing inside the support.
    for (double qq = 0.0; qq < 1.0; qq += 0.01) {
      EXPECT_GT(K::f(qq), 0.0) << label<K>() << " q=" << qq;
      EXPECT_LE(K::df(qq), 0.0) << label<K>() << " q=" << qq;
    }
  });
}

TEST(Kernels, CubicSplineBranchesJoinAtHalf) {
  // f and f' continuous at the knot q = 1/2 (1e-15: both branches give 1/4 and -3/2).
  for (double qq : {0.5 - 1e-14, 0.5}) {
    EXPECT_NEAR(CubicSpline<3>::f(qq), 0.25, 1e-13);
    EXPECT_NEAR(CubicSpline<3>::df(qq), -1.5, 1e-13);
  }
}

TEST(Kernels, GaussianMatchesSeedEquation3) {
  // Seed eqs. 3-4: W = exp(-x^2/h_s^2) / (h_s sqrt(pi))^d, grad W = -2 x/h_s^2 W, with
  // h_s = h/sqrt(2). Truncation + renormalisation + edge shift change W by < 3e-5 relative
  // for r <= 2 h_s (7.2e-6 from C_d, <= 1.6e-5 from the shift e^-18 (1 + 18(1 - q^2))).
  auto check = [](auto k) {
    using K = decltype(k);
    constexpr int dim = K::dim;
    const double h = 1.1;
    const double hs = h * K::seed_h_over_h;
    for (double x = 0.0; x <= 2.0 * hs; x += 0.1 * hs) {
      const double w_seed =
          std::exp(-x * x / (hs * hs)) / std::pow(hs * std::sqrt(std::numbers::pi), dim);
      EXPECT_NEAR(kernel_W<K>(x, h) / w_seed, 1.0, 3e-5) << dim << "D x=" << x;
      if (x > 0.0) {
        EXPECT_NEAR(kernel_dWdr<K>(x, h) / (-2.0 * x / (hs * hs) * w_seed), 1.0, 3e-5);
      }
    }
  };
  check(Gaussian<1>{});
  check(Gaussian<2>{});
  check(Gaussian<3>{});
}

TEST(Kernels, NeighbourNumbers) {
  // VALIDATION.md: cubic eta 1.2348 -> 48, Wendland C2 eta 1.487 -> 100 (3D). The eta values
  // are given to 5 and 4 digits: N is uncertain by 3 * 0.5e-4/1.2348 * 48 = 0.006 and
  // 3 * 0.5e-3/1.487 * 100 = 0.1.
  EXPECT_NEAR(neighbour_number(KernelType::cubic_spline, 1.2348, 3), 48.0, 0.01);
  EXPECT_NEAR(neighbour_number(KernelType::wendland_c2, 1.487, 3), 100.0, 0.1);
  // 2D and 1D forms: pi (gamma eta)^2, 2 gamma eta.
  EXPECT_NEAR(neighbour_number(KernelType::wendland_c4, 1.2, 2),
              std::numbers::pi * std::pow(WendlandC4<2>::gamma * 1.2, 2), 1e-12);
  EXPECT_NEAR(neighbour_number(KernelType::cubic_spline, 1.2, 1),
              2.0 * CubicSpline<1>::gamma * 1.2, 1e-12);
  // Round trip (1e-13 relative: pow and its inverse).
  for (int dim = 1; dim <= 3; ++dim) {
    for (KernelType t : all_kernel_types) {
      for (double eta : {1.0, 1.2348, 1.487, 2.0}) {
        const double n = neighbour_number(t, eta, dim);
        EXPECT_NEAR(eta_for_neighbours(t, n, dim), eta, 1e-13 * eta);
      }
    }
  }
  EXPECT_THROW(eta_for_neighbours(KernelType::cubic_spline, 0.0, 3), sph::InputError);
  EXPECT_THROW(neighbour_number(KernelType::cubic_spline, 1.2, 4), sph::InputError);
}

TEST(Kernels, NamesAndDispatch) {
  for (KernelType t : all_kernel_types) {
    EXPECT_EQ(parse_kernel_type(kernel_name(t)), t);
    EXPECT_EQ(with_kernel<3>(t, [](auto k) { return decltype(k)::type; }), t);
    EXPECT_EQ(with_kernel(t, 2, [](auto k) { return decltype(k)::dim; }), 2);
  }
  EXPECT_EQ(parse_kernel_type("wendland_c2"), KernelType::wendland_c2);
  EXPECT_THROW(parse_kernel_type("quintic"), sph::InputError);
  EXPECT_THROW(parse_kernel_type("Gaussian"), sph::InputError);
  EXPECT_DOUBLE_EQ(kernel_gamma(KernelType::wendland_c6, 3), WendlandC6<3>::gamma);
  static_assert(std::is_same_v<kernel_of_t<KernelType::wendland_c4, 2>, WendlandC4<2>>);
}

}  // namespace
