#include "sph/icgen/profile_check.hpp"

#include <cmath>
#include <cstdio>

namespace sph::icgen {

std::vector<std::string> profile_warnings(const Profile& p, const ProfileSpec& spec) {
  std::vector<std::string> out;
  for (std::size_t k = 0; k < spec.layers.size(); ++k) {
    const LayerEos& eos = spec.layers[k].eos;
    const double rho_ref = eos.reference_density;
    if (!std::isfinite(rho_ref) || !(rho_ref > 0)) continue;
    const ProfilePoint top = p.at(p.layer_radii[k], static_cast<int>(k));
    if (on_vapour_branch(top.rho, rho_ref)) {
      char buf[400];
      std::snprintf(buf, sizeof buf,
                    "layer %zu (%s): density %.4g kg/m^3 at its top (P = %.4g Pa, T = %.4g K) is "
                    "below 10%% of the material's reference density %.4g kg/m^3: the EOS puts "
                    "it on its expanded (vapour) branch there; a lower temperature keeps it "
                    "condensed",
                    k + 1, eos.name.c_str(), top.rho, top.P, top.T, rho_ref);
      out.emplace_back(buf);
    }
  }
  return out;
}

}  // namespace sph::icgen
