#include "sph/eos/material_ids.hpp"

#include <charconv>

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
  if (!p.has(Field::material_id)) return;
  const auto mat = p.integer(Field::material_id);
  for (std::size_t i = 0; i < p.size(); ++i)
    if (!is_known_material_id(mat[i]))
      throw InputError(where, "/PartType0/MaterialIDs entry " + std::to_string(i) +
                                  ": unknown material ID " + std::to_string(mat[i]) +
                                  " (SWIFT numbering: 0 ideal gas, 100-104 Tillotson, "
                                  "300-307 tables, 400-402 ANEOS, 900-909 custom)");
}

}  // namespace sph::eos
