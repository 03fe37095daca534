#include "sph/physics/hydro/config.hpp"

#include "sph/core/error.hpp"

namespace sph::physics {

DensityEstimate parse_density_estimate(const std::string& text, const std::string& where) {
  if (text == "standard") return DensityEstimate::standard;
  if (text == "interface") return DensityEstimate::interface;
  throw InputError(where,
                   "density_estimate must be \"standard\" or \"interface\" (got \"" + text + "\")");
}

const char* density_estimate_name(DensityEstimate e) {
  return e == DensityEstimate::interface ? "interface" : "standard";
}

}  // namespace sph::physics
