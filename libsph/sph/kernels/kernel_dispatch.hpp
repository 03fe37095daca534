#pragma once
// Runtime KernelType -> compile-time kernel tag. The branch is taken once, outside the
// particle loop; the callable is instantiated once per kernel so the pair loop has no
// per-pair branch on the kernel type:
//
//   with_kernel<3>(type, [&](auto kernel) {
//     using K = decltype(kernel);
//     for (...) rho += m * kernel_W<K>(r, h);
//   });
//
// All instantiations of the callable must return the same type (or void).
#include <stdexcept>
#include <utility>

#include "sph/kernels/kernel_shapes.hpp"
#include "sph/kernels/kernel_type.hpp"

namespace sph::kernels {

/// The kernel tag type for a compile-time (type, dimension) pair.
template <KernelType T, int Dim>
struct kernel_of;
template <int Dim>
struct kernel_of<KernelType::gaussian, Dim> { using type = Gaussian<Dim>; };
template <int Dim>
struct kernel_of<KernelType::cubic_spline, Dim> { using type = CubicSpline<Dim>; };
template <int Dim>
struct kernel_of<KernelType::wendland_c2, Dim> { using type = WendlandC2<Dim>; };
template <int Dim>
struct kernel_of<KernelType::wendland_c4, Dim> { using type = WendlandC4<Dim>; };
template <int Dim>
struct kernel_of<KernelType::wendland_c6, Dim> { using type = WendlandC6<Dim>; };
template <KernelType T, int Dim>
using kernel_of_t = typename kernel_of<T, Dim>::type;

/// Calls f(K{}) with K the kernel tag of `type` in Dim dimensions.
template <int Dim, class F>
decltype(auto) with_kernel(KernelType type, F&& f) {
  switch (type) {
    case KernelType::gaussian: return std::forward<F>(f)(Gaussian<Dim>{});
    case KernelType::cubic_spline: return std::forward<F>(f)(CubicSpline<Dim>{});
    case KernelType::wendland_c2: return std::forward<F>(f)(WendlandC2<Dim>{});
    case KernelType::wendland_c4: return std::forward<F>(f)(WendlandC4<Dim>{});
    case KernelType::wendland_c6: return std::forward<F>(f)(WendlandC6<Dim>{});
  }
  throw std::logic_error("with_kernel: invalid KernelType value");
}

/// Same with a runtime dimension (1, 2 or 3); throws std::invalid_argument otherwise.
/// Instantiates f for all 15 (kernel, dimension) pairs.
template <class F>
decltype(auto) with_kernel(KernelType type, int dim, F&& f) {
  switch (dim) {
    case 1: return with_kernel<1>(type, std::forward<F>(f));
    case 2: return with_kernel<2>(type, std::forward<F>(f));
    case 3: return with_kernel<3>(type, std::forward<F>(f));
    default: break;
  }
  throw std::invalid_argument("with_kernel: dimension must be 1, 2 or 3");
}

}  // namespace sph::kernels
