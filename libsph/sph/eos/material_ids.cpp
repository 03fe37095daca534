#include "sph/eos/material_ids.hpp"

#include <charconv>

namespace sph::eos {

const std::vector<MaterialIdInfo>& material_ids() {
  // SWIFT planetary IDs. Tillotson 100-104; SESAME-style tables 300-307; ANEOS 400-402.
  static const std::vector<MaterialIdInfo> ids{
      {0, "ideal_gas", EosType::ideal_gas},
      {100, "iron", EosType::tillotson},
      {101, "granite", EosType::tillotson},
      {102, "water", EosType::tillotson},
      {103, "basalt", EosType::tillotson},
      {104, "ice", EosType::tillotson},
      {300, "sesame_iron", EosType::sesame},
      {301, "sesame_basalt", EosType::sesame},
      {302, "sesame_water", EosType::sesame},
      {303, "ss08_water", EosType::sesame},
      {304, "aqua", EosType::sesame},
      {305, "cms19_h", EosType::sesame},
      {306, "cms19_he", EosType::sesame},
      {307, "cd21_hhe", EosType::sesame},
      {400, "forsterite", EosType::aneos},
      {401, "aneos_iron", EosType::aneos},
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

}  // namespace sph::eos
