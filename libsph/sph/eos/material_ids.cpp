#include "sph/eos/material_ids.hpp"

#include <charconv>
#include <span>
#include <sstream>

#include "sph/core/error.hpp"

namespace sph::eos {

const std::vector<MaterialIdInfo>& material_ids() {
  // SWIFT planetary IDs. Tillotson 100-104; SESAME-style tables 300-307; ANEOS 400-402.
  static const std::vector<MaterialIdInfo> ids{
      {0, "ideal_gas", EosType::ideal_gas},   {100, "iron", EosType::tillotson},
      {101, "granite", EosType::tillotson},   {102, "water", EosType::tillotson},
      {103, "basalt", EosType::tillotson},    {104, "ice", EosType::tillotson},
      {300, "sesame_iron", EosType::sesame},  {301, "sesame_basalt", EosType::sesame},
      {302, "sesame_water", EosType::sesame}, {303, "ss08_water", EosType::sesame},
      {304, "aqua", EosType::sesame},         {305, "cms19_h", EosType::sesame},
      {306, "cms19_he", EosType::sesame},     {307, "cd21_hhe", EosType::sesame},
      {400, "forsterite", EosType::aneos},    {401, "aneos_iron", EosType::aneos},
      {402, "fe85si15", EosType::aneos},
  };
  return ids;
}

bool is_known_material_id(std::int64_t id) {
  if (id >= 900 && id <= 909) return true;
  for (const auto& m : material_ids())
    if (m.id == id) return true;
  return false;
}

std::string material_name(std::int64_t id) {
  for (const auto& m : material_ids())
    if (m.id == id) return std::string(m.name);
  if (id >= 900 && id <= 909) return "custom_" + std::to_string(id - 900);
  return "id " + std::to_string(id);
}

std::optional<int> material_id_from_string(std::string_view text) {
  for (const auto& m : material_ids())
    if (m.name == text) return m.id;
  int id = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), id);
  if (ec == std::errc() && ptr == text.data() + text.size() && is_known_material_id(id)) return id;
  return std::nullopt;
}

void check_material_ids(const Particles& p, const std::string& where) {
  const bool has_mat = p.has(Field::material_id);
  const auto mat = has_mat ? p.integer(Field::material_id) : std::span<const std::int64_t>{};
  for (std::size_t i = 0; i < mat.size(); ++i)
    if (!is_known_material_id(mat[i]))
      throw InputError(where, "/PartType0/MaterialIDs entry " + std::to_string(i) +
                                  ": unknown material ID " + std::to_string(mat[i]) +
                                  " (SWIFT numbering: 0 ideal gas, 100-104 Tillotson, "
                                  "300-307 tables, 400-402 ANEOS, 900-909 custom)");
  // u < 0: only a Tillotson material takes it (down to -E0 eta^2/2, checked at the run's
  // start, when densities are known: Materials::lowest_internal_energy); a custom ID's EOS is
  // the scene's, so the run checks it too. A file without material IDs is an ideal gas.
  if (!p.has(Field::internal_energy)) return;
  const auto u = p.real(Field::internal_energy);
  for (std::size_t i = 0; i < u.size(); ++i) {
    if (!(u[i] < 0)) continue;
    const std::int64_t id = has_mat ? mat[i] : 0;
    const auto type = static_cast<EosType>(id / 100);
    if (type == EosType::tillotson || type == EosType::custom) continue;
    std::ostringstream m;
    m.precision(17);
    m << "/PartType0/InternalEnergies entry " << i << " is negative (" << u[i] << ") for "
      << material_name(id) << " (material " << id << "): only Tillotson materials take u < 0";
    throw InputError(where, m.str());
  }
}

}  // namespace sph::eos
