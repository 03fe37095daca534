#pragma once
// One-dimensional root finding for the EOS and profile solvers: GSL's Brent (Brent 1973) with
// errors as NumericalError instead of GSL's abort.
#include <functional>
#include <string>

namespace sph {

/// The root of f in [lo, hi] (f(lo) and f(hi) of opposite signs or zero) to a bracket of
/// relative width `relative_width`. `what` names the equation in the error message.
double brent_root(const std::function<double(double)>& f, double lo, double hi,
                  const std::string& what, double relative_width = 1e-13);

}  // namespace sph
