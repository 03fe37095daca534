#include "sph/icgen/profile_args.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "sph/core/error.hpp"
#include "sph/core/format.hpp"
#include "sph/eos/material_ids.hpp"

namespace sph::icgen {
namespace {

std::string known_names() {
  std::string s;
  for (const auto& m : eos::material_ids()) {
    if (!s.empty()) s += ", ";
    s += m.name;
  }
  return s;
}

}  // namespace

LayerArg parse_layer_arg(std::string_view text, const std::string& where) {
  LayerArg arg;
  arg.text = std::string(text);
  std::vector<std::string> parts;
  std::size_t start = 0;
  for (;;) {
    const std::size_t colon = text.find(':', start);
    parts.emplace_back(text.substr(start, colon == std::string_view::npos ? colon : colon - start));
    if (colon == std::string_view::npos) break;
    start = colon + 1;
  }
  const std::string quoted = "'" + arg.text + "'";
  if (parts.size() > 3)
    throw InputError(where, "layer " + quoted + " is not MATERIAL[:MASS_FRACTION[:THERMAL]]");
  const auto id = eos::material_id_from_string(parts[0]);
  if (!id)
    throw InputError(where, "unknown material '" + parts[0] + "' in layer " + quoted +
                                " (a SWIFT material ID or one of: " + known_names() + ")");
  arg.material_id = *id;
  if (parts.size() >= 2 && !parts[1].empty()) {
    char* end = nullptr;
    const double f = std::strtod(parts[1].c_str(), &end);
    if (end == parts[1].c_str() + parts[1].size()) {
      if (!(f > 0 && f <= 1))
        throw InputError(where,
                         "mass fraction " + parts[1] + " of layer " + quoted + " is not in (0, 1]");
      arg.mass_fraction = f;
    } else if (parts.size() == 2) {
      // "granite:adiabatic": a thermal spec where the fraction would be (the rest).
      arg.thermal = parse_thermal(parts[1], where + " " + quoted);
    } else {
      throw InputError(where,
                       "mass fraction '" + parts[1] + "' of layer " + quoted + " is not a number");
    }
  }
  if (parts.size() == 3) arg.thermal = parse_thermal(parts[2], where + " " + quoted);
  return arg;
}

std::vector<double> resolve_mass_fractions(const std::vector<LayerArg>& layers,
                                           const std::string& where) {
  if (layers.empty()) throw InputError(where, "at least one layer is needed");
  std::vector<double> f(layers.size(), 0.0);
  double sum = 0;
  for (std::size_t k = 0; k < layers.size(); ++k) {
    if (layers[k].mass_fraction) {
      f[k] = *layers[k].mass_fraction;
      sum += f[k];
    } else if (k + 1 < layers.size()) {
      throw InputError(where, "layer '" + layers[k].text +
                                  "' has no mass fraction (only the last layer may take the rest)");
    }
  }
  // 1e-6: fractions are typed with a few digits; a sum off by more is a mistake, not rounding.
  constexpr double slack = 1e-6;
  if (sum > 1.0 + slack)
    throw InputError(where, "mass fractions sum to " + format_number(sum) + " > 1");
  if (!layers.back().mass_fraction) {
    f.back() = 1.0 - sum;
    if (!(f.back() > slack))
      throw InputError(where, "nothing is left for the last layer '" + layers.back().text +
                                  "' (the others sum to " + format_number(sum) + ")");
  } else if (std::abs(sum - 1.0) > slack) {
    throw InputError(where,
                     "mass fractions sum to " + format_number(sum) +
                         ", not 1 (leave the last layer's fraction out to give it the rest)");
  }
  // Exact sum 1 for the solver.
  double total = 0;
  for (double x : f) total += x;
  for (double& x : f) x /= total;
  return f;
}

}  // namespace sph::icgen
