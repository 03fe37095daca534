#pragma once
// The named particle fields. A field is one row of the table in fields.cpp: its name in code,
// its SWIFT snapshot name (and the IC alias SWIFT reads), its kind, its physical dimension
// (for the /Units conversion factors) and whether snapshots carry it. Adding a field (stress,
// damage, ...) is one enum entry plus one table row; hot code indexes fields by enum, never by
// string.
#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

namespace sph {

enum class Field : std::uint8_t {
  position,
  velocity,
  mass,
  smoothing_length,
  internal_energy,
  density,
  pressure,
  particle_id,
  material_id,
  acceleration,
  internal_energy_rate,
  sound_speed,
  temperature,
  entropy,
  potential,
  grad_h,            // Omega_i of Springel & Hernquist (2002), eq. 8
  velocity_divergence,
  velocity_curl,     // |curl v|, for the Balsara switch
  signal_velocity,   // max_j v_sig,ij
  neighbour_count,
  velocity_half,          // leapfrog: v at the half step while forces use the predicted v
  internal_energy_half,   // leapfrog: u at the half step
  peak_pressure,
  clump_id,
  remnant_id,
  disk_component,  // analyze disk: 0 planet, 1 disk, 2 escaping
  count_  // number of fields, keep last
};

inline constexpr std::size_t field_count = static_cast<std::size_t>(Field::count_);

enum class FieldKind : std::uint8_t { real, vector3, integer };

/// Exponents of mass, length, time and temperature in the field's unit (SWIFT's U_M, U_L, U_t,
/// U_T exponents), used to convert files written in other units to SI.
struct Dimension {
  double mass = 0, length = 0, time = 0, temperature = 0;
};

struct FieldInfo {
  Field field;
  std::string_view name;        ///< name in code and messages, e.g. "smoothing_length"
  std::string_view swift_name;  ///< SWIFT snapshot dataset, e.g. "SmoothingLengths"
  std::string_view ic_name;     ///< SWIFT IC dataset, e.g. "SmoothingLength" (empty: same)
  FieldKind kind;
  Dimension dimension;
  bool written;                 ///< snapshots carry it when it is allocated
  std::string_view description;
};

/// Metadata of one field.
const FieldInfo& info(Field f);
/// All fields in enum order.
const std::array<FieldInfo, field_count>& all_fields();
/// The field whose code name, SWIFT name or IC name is `name`.
std::optional<Field> field_by_name(std::string_view name);

constexpr std::size_t index(Field f) { return static_cast<std::size_t>(f); }

}  // namespace sph
