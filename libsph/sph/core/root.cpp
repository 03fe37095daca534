#include "sph/core/root.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_roots.h>

#include <exception>
#include <memory>

#include "sph/core/error.hpp"

namespace sph {

double brent_root(const std::function<double(double)>& f, double lo, double hi,
                  const std::string& what, double relative_width) {
  struct Params {
    const std::function<double(double)>* f;
    std::exception_ptr error;
  } params{&f, nullptr};
  gsl_function F;
  F.function = [](double x, void* p) {
    auto* q = static_cast<Params*>(p);
    try {
      return (*q->f)(x);
    } catch (...) {
      q->error = std::current_exception();
      return 0.0;  // ends the iteration; the error is rethrown below
    }
  };
  F.params = &params;
  std::unique_ptr<gsl_root_fsolver, void (*)(gsl_root_fsolver*)> s(
      gsl_root_fsolver_alloc(gsl_root_fsolver_brent), gsl_root_fsolver_free);
  gsl_error_handler_t* old = gsl_set_error_handler_off();
  int status = gsl_root_fsolver_set(s.get(), &F, lo, hi);
  double x = 0.5 * (lo + hi);
  for (int it = 0; status == GSL_SUCCESS && it < 200 && !params.error; ++it) {
    status = gsl_root_fsolver_iterate(s.get());
    if (status != GSL_SUCCESS) break;
    x = gsl_root_fsolver_root(s.get());
    status = gsl_root_test_interval(gsl_root_fsolver_x_lower(s.get()),
                                    gsl_root_fsolver_x_upper(s.get()), 0.0, relative_width);
    if (status == GSL_SUCCESS) break;
    if (status == GSL_CONTINUE) status = GSL_SUCCESS;
  }
  gsl_set_error_handler(old);
  if (params.error) std::rethrow_exception(params.error);
  if (status != GSL_SUCCESS)
    throw NumericalError(what + ": root finding failed (" + gsl_strerror(status) + ")");
  return x;
}

}  // namespace sph
