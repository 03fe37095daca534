#pragma once
// SWIFT's planetary material IDs (type*100 + index; swiftsim equation_of_state/planetary):
// the numbers shared by snapshots, scenes and the command lines. The equations of state and
// their parameters live beside this (materials.hpp).
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "sph/core/particles.hpp"

namespace sph::eos {

/// EOS type: the hundreds digit of a material ID.
enum class EosType : int {
  ideal_gas = 0,
  tillotson = 1,
  hubbard_macfarlane = 2,
  sesame = 3,
  aneos = 4,
  custom = 9,
};

struct MaterialIdInfo {
  int id;
  std::string_view name;  ///< name accepted on command lines, e.g. "granite"
  EosType type;
};

/// The built-in IDs with their names.
const std::vector<MaterialIdInfo>& material_ids();
/// True if `id` is a SWIFT planetary material ID this toolchain knows (built-in or in the
/// custom range 900-909).
bool is_known_material_id(std::int64_t id);
/// InputError(where, ...) naming the first particle whose material ID is not known, or whose
/// u is negative although its material cannot take it (only Tillotson can; set as
/// io::ReadOptions::check by the programs that read initial conditions).
void check_material_ids(const Particles& p, const std::string& where);
/// The name of a known ID ("id 123" otherwise).
std::string material_name(std::int64_t id);
/// A material given by name or by number, e.g. "granite" or "101".
std::optional<int> material_id_from_string(std::string_view text);

}  // namespace sph::eos
