#pragma once
// Kernel value, radial derivative and h-derivative for a kernel tag K (kernel_shapes.hpp):
//   W(r,h)     = C_d / H^d f(q),            q = r/H, H = gamma h
//   dW/dr      = C_d / H^(d+1) f'(q)        (grad_i W = dW/dr * (x_i - x_j) / r)
//   dW/dh      = -(d W + r dW/dr) / h       (Price 2012, J. Comput. Phys. 231, 759, eq. 32:
//                                            W scales as h^-d w(r/h))
// All are zero for r >= H. r >= 0 and h > 0 are the caller's responsibility (no checks in
// the hot path).
#include "sph/kernels/kernel_shapes.hpp"

namespace sph::kernels {

struct KernelValue {
  double W;     ///< kernel value [m^-d]
  double dWdr;  ///< dW/dr [m^-(d+1)]
  double dWdh;  ///< dW/dh at fixed r [m^-(d+1)]
};

/// Support radius H = gamma_K h.
template <class K>
constexpr double support_radius(double h) noexcept {
  return K::gamma * h;
}

/// W at the origin, C_d f(0) / H^d (the self-contribution to the density).
template <class K>
inline double kernel_W0(double h) noexcept {
  const double H_inv = 1.0 / (K::gamma * h);
  return K::norm * K::f(0.0) * detail::ipow<K::dim>(H_inv);
}

template <class K>
inline double kernel_W(double r, double h) noexcept {
  const double H_inv = 1.0 / (K::gamma * h);
  return K::norm * detail::ipow<K::dim>(H_inv) * K::f(r * H_inv);
}

template <class K>
inline double kernel_dWdr(double r, double h) noexcept {
  const double H_inv = 1.0 / (K::gamma * h);
  return K::norm * detail::ipow<K::dim + 1>(H_inv) * K::df(r * H_inv);
}

template <class K>
inline double kernel_dWdh(double r, double h) noexcept {
  const double H_inv = 1.0 / (K::gamma * h);
  const double q = r * H_inv;
  return -K::norm * detail::ipow<K::dim>(H_inv) / h * (K::dim * K::f(q) + q * K::df(q));
}

/// W, dW/dr and dW/dh together (one division, shared powers).
template <class K>
inline KernelValue kernel_eval(double r, double h) noexcept {
  const double h_inv = 1.0 / h;
  const double H_inv = h_inv * (1.0 / K::gamma);
  const double q = r * H_inv;
  const double c = K::norm * detail::ipow<K::dim>(H_inv);
  const double f = K::f(q);
  const double df = K::df(q);
  return {c * f, c * H_inv * df, -c * h_inv * (K::dim * f + q * df)};
}

}  // namespace sph::kernels
