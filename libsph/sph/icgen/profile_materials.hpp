#pragma once
// The real materials (sph/eos) as the profile solver's LayerEos: density(P, T),
// internal_energy(rho, T) and the adiabat, per EOS kind:
//  - Tillotson: u = u_cold(rho) + c_v T (WoMa, SWIFT), adiabat from the cold curve
//    (adiabat_from_cold_curve, profile_eos.hpp): the adiabatic Tillotson profile that WoMa does
//    not offer;
//  - ideal gas: Poisson's adiabat T ~ P^((gamma-1)/gamma), dT/dP = (gamma-1)/gamma T/P;
//  - tables: the first law on the table's u(rho, T) and P(rho, u) (adiabat_from_first_law),
//    the isentrope that sph/eos integrates for tables without an entropy column.
#include <string>

#include "sph/eos/material.hpp"
#include "sph/icgen/profile_eos.hpp"

namespace sph::icgen {

/// The solver's view of `material` (copied; the LayerEos owns it).
LayerEos layer_eos_from_material(const eos::Material& material);

/// A built-in material (sph::eos::Materials::with_builtins: ideal gas 0, Tillotson 100-104)
/// by SWIFT ID. Throws InputError(where, ...) naming the ID if there is none (e.g. a table
/// material, which needs its file).
LayerEos builtin_layer_eos(int material_id, const std::string& where);

}  // namespace sph::icgen
