#pragma once
// The built-in materials (SWIFT's IDs), each with the source of its parameters. The values
// themselves live in material_data.cpp, and only there.
#include <vector>

#include "sph/eos/material.hpp"

namespace sph::eos {

/// Built-in materials with analytic EOS: ideal gas (0) and Tillotson (100-104). Tabulated IDs
/// (300s, 400s) need a table file from the user and are not listed here.
const std::vector<Material>& builtin_materials();
/// The built-in material with this ID, or nullptr.
const Material* find_builtin_material(std::int64_t id);
/// Benz & Asphaug (1999) ice (rho0 = 917), not SWIFT's ID 104 set; for scenes that want it
/// (`[materials.900] preset = "ice_benz_asphaug_1999"`).
const Material& ice_benz_asphaug_1999();

}  // namespace sph::eos
