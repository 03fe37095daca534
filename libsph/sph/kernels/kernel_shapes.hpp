#pragma once
// SPH kernel shapes in SWIFT's smoothing-length convention (Dehnen & Aly 2012, MNRAS 425,
// 1068, sec. 2.1 and Table 1). Every kernel is written as
//
//     W(r, h) = C_d / H^d * f(q),   q = r / H in [0, 1],   H = gamma * h,
//
// where H is the support radius and h the "smoothing length" defined by D&A as twice the
// kernel's standard deviation, h = 2 sigma with sigma^2 = (1/d) Int x^2 W(x) d^dx. gamma = H/h
// then follows from the shape alone: gamma = 1 / (2 sigma_1) with sigma_1 the standard
// deviation of the support-1 kernel. The values below are exact closed forms of that
// definition (derived symbolically; tests/unit/kernels.cpp re-derives them by quadrature) and
// agree with SWIFT's kernel_hydro.h to its 6-7 printed digits (SWIFT prints 2.171239 for 2D
// Wendland C4, exact sqrt(231)/7 = 2.1712406).
//
// Each shape is an empty tag type, templated on the dimension, so that physics loops are
// instantiated per kernel (see kernel_dispatch.hpp) and f/df inline into the pair loop.
// f and df return 0 for q >= 1 (compact support); q must be >= 0.
#include <cmath>

#include "sph/kernels/kernel_type.hpp"

namespace sph::kernels {

namespace detail {
template <int N>
constexpr double ipow(double x) noexcept {
  if constexpr (N == 0) {
    return 1.0;
  } else {
    return x * ipow<N - 1>(x);
  }
}
inline constexpr double pi = 3.14159265358979323846;
}  // namespace detail

/// Cubic spline M4 (Monaghan & Lattanzio 1985), D&A 2012 Table 1; support-1 form
/// f = 1 - 6q^2 + 6q^3 (q < 1/2), 2(1-q)^3 (1/2 <= q < 1). Same form in all dimensions.
template <int Dim>
struct CubicSpline {
  static_assert(Dim >= 1 && Dim <= 3, "dimension must be 1, 2 or 3");
  static constexpr int dim = Dim;
  static constexpr KernelType type = KernelType::cubic_spline;
  // gamma = sqrt(3), 7 sqrt(62)/31, sqrt(30)/3; C_d = 4/3, 40/(7 pi), 8/pi.
  static constexpr double gamma = Dim == 1   ? 1.7320508075688772
                                  : Dim == 2 ? 1.7780017780026670
                                             : 1.8257418583505537;
  static constexpr double norm = Dim == 1   ? 4.0 / 3.0
                                 : Dim == 2 ? 40.0 / (7.0 * detail::pi)
                                            : 8.0 / detail::pi;
  static constexpr double f(double q) noexcept {
    if (q < 0.5) return 1.0 + q * q * (6.0 * q - 6.0);
    const double t = q < 1.0 ? 1.0 - q : 0.0;
    return 2.0 * t * t * t;
  }
  static constexpr double df(double q) noexcept {
    if (q < 0.5) return q * (18.0 * q - 12.0);
    const double t = q < 1.0 ? 1.0 - q : 0.0;
    return -6.0 * t * t;
  }
};

/// Wendland C2 (Wendland 1995; D&A 2012 Table 1). Wendland functions depend on the
/// dimension: psi_{1,1} = (1-q)^3 (1+3q) in 1D, psi_{2,1} = (1-q)^4 (1+4q) in 2D and 3D.
template <int Dim>
struct WendlandC2 {
  static_assert(Dim >= 1 && Dim <= 3, "dimension must be 1, 2 or 3");
  static constexpr int dim = Dim;
  static constexpr KernelType type = KernelType::wendland_c2;
  // gamma = sqrt(42)/4, 3 sqrt(10)/5, sqrt(15)/2; C_d = 5/4, 7/pi, 21/(2 pi).
  static constexpr double gamma = Dim == 1   ? 1.6201851746019651
                                  : Dim == 2 ? 1.8973665961010276
                                             : 1.9364916731037085;
  static constexpr double norm = Dim == 1   ? 5.0 / 4.0
                                 : Dim == 2 ? 7.0 / detail::pi
                                            : 21.0 / (2.0 * detail::pi);
  static constexpr double f(double q) noexcept {
    const double t = q < 1.0 ? 1.0 - q : 0.0;
    if constexpr (Dim == 1) {
      return t * t * t * (1.0 + 3.0 * q);
    } else {
      return detail::ipow<4>(t) * (1.0 + 4.0 * q);
    }
  }
  static constexpr double df(double q) noexcept {
    const double t = q < 1.0 ? 1.0 - q : 0.0;
    if constexpr (Dim == 1) {
      return -12.0 * q * t * t;
    } else {
      return -20.0 * q * t * t * t;
    }
  }
};

/// Wendland C4 (D&A 2012 Table 1): (1-q)^5 (1 + 5q + 8q^2) in 1D,
/// (1-q)^6 (1 + 6q + 35/3 q^2) in 2D and 3D.
template <int Dim>
struct WendlandC4 {
  static_assert(Dim >= 1 && Dim <= 3, "dimension must be 1, 2 or 3");
  static constexpr int dim = Dim;
  static constexpr KernelType type = KernelType::wendland_c4;
  // gamma = sqrt(15)/2, sqrt(231)/7, sqrt(78)/4; C_d = 3/2, 9/pi, 495/(32 pi).
  static constexpr double gamma = Dim == 1   ? 1.9364916731037085
                                  : Dim == 2 ? 2.1712405933672376
                                             : 2.2079402165819617;
  static constexpr double norm = Dim == 1   ? 3.0 / 2.0
                                 : Dim == 2 ? 9.0 / detail::pi
                                            : 495.0 / (32.0 * detail::pi);
  static constexpr double f(double q) noexcept {
    const double t = q < 1.0 ? 1.0 - q : 0.0;
    if constexpr (Dim == 1) {
      return detail::ipow<5>(t) * (1.0 + q * (5.0 + 8.0 * q));
    } else {
      return detail::ipow<6>(t) * (1.0 + q * (6.0 + (35.0 / 3.0) * q));
    }
  }
  static constexpr double df(double q) noexcept {
    const double t = q < 1.0 ? 1.0 - q : 0.0;
    if constexpr (Dim == 1) {
      return -14.0 * q * detail::ipow<4>(t) * (1.0 + 4.0 * q);
    } else {
      return -(56.0 / 3.0) * q * detail::ipow<5>(t) * (1.0 + 5.0 * q);
    }
  }
};

/// Wendland C6 (D&A 2012 Table 1): (1-q)^7 (1 + 7q + 19q^2 + 21q^3) in 1D,
/// (1-q)^8 (1 + 8q + 25q^2 + 32q^3) in 2D and 3D.
template <int Dim>
struct WendlandC6 {
  static_assert(Dim >= 1 && Dim <= 3, "dimension must be 1, 2 or 3");
  static constexpr int dim = Dim;
  static constexpr KernelType type = KernelType::wendland_c6;
  // gamma = sqrt(78)/4, sqrt(210)/6, sqrt(6); C_d = 55/32, 78/(7 pi), 1365/(64 pi).
  static constexpr double gamma = Dim == 1   ? 2.2079402165819617
                                  : Dim == 2 ? 2.4152294576982398
                                             : 2.4494897427831781;
  static constexpr double norm = Dim == 1   ? 55.0 / 32.0
                                 : Dim == 2 ? 78.0 / (7.0 * detail::pi)
                                            : 1365.0 / (64.0 * detail::pi);
  static constexpr double f(double q) noexcept {
    const double t = q < 1.0 ? 1.0 - q : 0.0;
    if constexpr (Dim == 1) {
      return detail::ipow<7>(t) * (1.0 + q * (7.0 + q * (19.0 + 21.0 * q)));
    } else {
      return detail::ipow<8>(t) * (1.0 + q * (8.0 + q * (25.0 + 32.0 * q)));
    }
  }
  static constexpr double df(double q) noexcept {
    const double t = q < 1.0 ? 1.0 - q : 0.0;
    if constexpr (Dim == 1) {
      return -6.0 * q * detail::ipow<6>(t) * (3.0 + q * (18.0 + 35.0 * q));
    } else {
      return -22.0 * q * detail::ipow<7>(t) * (1.0 + q * (7.0 + 16.0 * q));
    }
  }
};

/// Gaussian of the seed (eqs. 3-4): W = exp(-(r/h_s)^2) / (pi^{d/2} h_s^d). Its standard
/// deviation per axis is h_s/sqrt(2), so in the D&A convention h = 2 sigma = sqrt(2) h_s.
/// Truncated at H = 3 h (= 3 sqrt(2) h_s = 4.243 h_s), i.e. gamma = 3 in every dimension and
/// exp(-(r/h_s)^2) = exp(-a q^2) with a = 2 gamma^2 = 18. Mass of the untruncated Gaussian
/// beyond H: 1D erfc(sqrt 18) = 1.97e-9, 2D e^-18 = 1.52e-8, 3D 7.49e-8.
/// To make W and dW/dr vanish continuously at q = 1 (no force jump at the support edge) the
/// shape is f = exp(-a q^2) - e^-a (1 + a (1 - q^2)); the subtracted term is <= 19 e^-18 =
/// 2.9e-7 of the peak. C_d renormalises the truncated, shifted shape to unit integral (closed
/// form with erf, evaluated to 20 digits); before renormalisation its integral is 1 - 9.5e-7
/// (1D), 1 - 2.8e-6 (2D), 1 - 7.2e-6 (3D) of the untruncated Gaussian's.
template <int Dim>
struct Gaussian {
  static_assert(Dim >= 1 && Dim <= 3, "dimension must be 1, 2 or 3");
  static constexpr int dim = Dim;
  static constexpr KernelType type = KernelType::gaussian;
  static constexpr double gamma = 3.0;
  /// a = (H/h_s)^2 = 2 gamma^2, the exponent at the support edge.
  static constexpr double a = 2.0 * gamma * gamma;
  /// e^-a.
  static constexpr double exp_minus_a = 1.5229979744712628e-08;
  /// h_s / h: the seed's smoothing length in units of the D&A smoothing length.
  static constexpr double seed_h_over_h = 0.70710678118654752;
  static constexpr double norm = Dim == 1   ? 2.3936559559291135
                                 : Dim == 2 ? 5.7295937456572333
                                            : 13.714724783761690;
  static double f(double q) noexcept {
    if (q >= 1.0) return 0.0;
    const double q2 = q * q;
    return std::exp(-a * q2) - exp_minus_a * (1.0 + a * (1.0 - q2));
  }
  static double df(double q) noexcept {
    if (q >= 1.0) return 0.0;
    return -2.0 * a * q * (std::exp(-a * q * q) - exp_minus_a);
  }
};

}  // namespace sph::kernels
