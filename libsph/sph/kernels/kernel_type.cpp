#include "sph/kernels/kernel_type.hpp"

#include <cmath>
#include <string>

#include "sph/core/error.hpp"
#include "sph/kernels/kernel_dispatch.hpp"

namespace sph::kernels {

namespace {
// Volume of the unit ball in dim dimensions: 2, pi, 4 pi/3.
double unit_ball_volume(int dim) {
  switch (dim) {
    case 1:
      return 2.0;
    case 2:
      return detail::pi;
    case 3:
      return 4.0 * detail::pi / 3.0;
    default:
      break;
  }
  throw InputError("kernel", "dimension must be 1, 2 or 3 (got " + std::to_string(dim) + ")");
}
}  // namespace

std::string_view kernel_name(KernelType type) noexcept {
  switch (type) {
    case KernelType::gaussian:
      return "gaussian";
    case KernelType::cubic_spline:
      return "cubic_spline";
    case KernelType::wendland_c2:
      return "wendland_c2";
    case KernelType::wendland_c4:
      return "wendland_c4";
    case KernelType::wendland_c6:
      return "wendland_c6";
  }
  return "unknown";
}

std::optional<KernelType> find_kernel_type(std::string_view name) {
  for (KernelType t : all_kernel_types)
    if (kernel_name(t) == name) return t;
  return std::nullopt;
}

std::string kernel_names() {
  std::string names;
  for (KernelType t : all_kernel_types) {
    if (!names.empty()) names += ", ";
    names += kernel_name(t);
  }
  return names;
}

KernelType parse_kernel_type(std::string_view name) {
  if (const auto t = find_kernel_type(name)) return *t;
  throw InputError("kernel", "unknown kernel '" + std::string(name) + "' (expected one of " +
                                 kernel_names() + ")");
}

double kernel_gamma(KernelType type, int dim) {
  (void)unit_ball_volume(dim);  // validates dim with an InputError
  return with_kernel(type, dim, [](auto k) { return decltype(k)::gamma; });
}

double neighbour_number(KernelType type, double eta, int dim) {
  const double x = kernel_gamma(type, dim) * eta;
  return unit_ball_volume(dim) * std::pow(x, dim);
}

double eta_for_neighbours(KernelType type, double n_ngb, int dim) {
  if (!(n_ngb > 0.0)) {
    throw InputError("kernel",
                     "neighbour number must be positive (got " + std::to_string(n_ngb) + ")");
  }
  const double x = std::pow(n_ngb / unit_ball_volume(dim), 1.0 / dim);
  return x / kernel_gamma(type, dim);
}

}  // namespace sph::kernels
