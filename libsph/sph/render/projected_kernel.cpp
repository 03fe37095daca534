#include "sph/render/projected_kernel.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>

#include <cmath>
#include <functional>
#include <memory>
#include <numbers>
#include <stdexcept>

#include "sph/kernels/kernels.hpp"

namespace sph::render {

namespace {
constexpr std::size_t nodes = 8193;

double integrate(const std::function<double(double)>& f, double a, double b) {
  if (!(b > a)) return 0.0;
  std::unique_ptr<gsl_integration_workspace, void (*)(gsl_integration_workspace*)> work(
      gsl_integration_workspace_alloc(200), gsl_integration_workspace_free);
  gsl_function g;
  g.function = [](double x, void* p) {
    return (*static_cast<const std::function<double(double)>*>(p))(x);
  };
  g.params = const_cast<std::function<double(double)>*>(&f);
  double result = 0, error = 0;
  const auto old = gsl_set_error_handler_off();
  const int status = gsl_integration_qag(&g, a, b, 1e-13, 1e-10, 200, GSL_INTEG_GAUSS31, work.get(),
                                         &result, &error);
  gsl_set_error_handler(old);
  if (status != GSL_SUCCESS && status != GSL_EROUND)
    throw std::runtime_error("projected kernel: quadrature failed");
  return result;
}
}  // namespace

ProjectedKernel::ProjectedKernel(kernels::KernelType type)
    : type_(type), gamma_(kernels::kernel_gamma(type, 3)) {
  value_.resize(nodes);
  column_.resize(nodes);
  plane_total_.resize(nodes);
  kernels::with_kernel<3>(type, [&](auto kernel) {
    using K = decltype(kernel);
    const auto f = [](double q) { return K::norm * K::f(q); };
    for (std::size_t k = 0; k < nodes; ++k) {
      // The node: q for plane_total, q^2 for value and column.
      const double q = static_cast<double>(k) / static_cast<double>(nodes - 1), q2 = q;
      value_[k] = f(std::sqrt(q2));
      const double half_chord = std::sqrt(std::max(0.0, 1.0 - q2));
      // Int_{-c}^{c} f(sqrt(q^2 + s^2)) ds, twice the half.
      column_[k] =
          2.0 * integrate([&](double s) { return f(std::sqrt(q2 + s * s)); }, 0.0, half_chord);
      plane_total_[k] =
          2.0 * std::numbers::pi * integrate([&](double t) { return f(t) * t; }, q, 1.0);
    }
  });
  column_.back() = plane_total_.back() = value_.back() = 0.0;
}

}  // namespace sph::render
