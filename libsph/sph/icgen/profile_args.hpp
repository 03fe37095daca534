#pragma once
// The text forms of a profile's layers, as `icgen profile --layer` takes them (PRODUCT.md):
// MATERIAL[:MASS_FRACTION[:THERMAL]], innermost first; the last layer's fraction may be left
// out ("granite", "granite:", "granite::adiabatic" or "granite:adiabatic"): it takes the rest.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "sph/icgen/profile_thermal.hpp"

namespace sph::icgen {

struct LayerArg {
  std::string text;      ///< as given, for messages
  int material_id = -1;  ///< SWIFT ID (from a name or a number)
  std::optional<double> mass_fraction;
  std::optional<Thermal> thermal;  ///< overrides the default thermal profile
};

/// Parse one layer. Throws InputError(where, ...) naming the text for an unknown material,
/// a fraction that is not a number in (0, 1], or a bad thermal spec.
LayerArg parse_layer_arg(std::string_view text, const std::string& where);

/// The mass fraction of every layer: the given ones, and the rest for the last if it has none.
/// Throws InputError(where, ...) if a non-last layer has no fraction, the fractions sum to
/// more than 1 (or, all given, to other than 1 within 1e-6), or nothing is left for the rest.
std::vector<double> resolve_mass_fractions(const std::vector<LayerArg>& layers,
                                           const std::string& where);

}  // namespace sph::icgen
