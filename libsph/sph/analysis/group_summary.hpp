#pragma once
// Properties of a set of particles (a clump or a remnant) and the tables `analyze clumps` and
// `analyze remnants` print (PRODUCT.md "Output formats", a contract: columns are only ever
// added at the end). TSV: `id n_particles mass mass_fraction x y z vx vy vz`, then
// `mass_<material_id>` for every material in the snapshot (ascending ID), then, for remnants,
// `spin_period L_x L_y L_z`. JSON: {"total_mass", "unbound_mass", [extra totals],
// "clumps"|"remnants": [{same keys}]}, largest first. SI units.
#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "sph/core/particles.hpp"

namespace sph::analysis {

struct GroupSummary {
  std::int64_t id = 0;  ///< 1 = the most massive
  std::size_t n_particles = 0;
  double mass = 0.0, mass_fraction = 0.0;
  std::array<double, 3> com{0, 0, 0}, velocity{0, 0, 0};
  std::map<std::int64_t, double> material_mass;
  /// Remnants only: spin angular momentum about the centre of mass (kg m^2/s) and the spin
  /// period 2 pi I / |L| with I the moment of inertia about the axis of L (infinite if L = 0).
  std::optional<std::array<double, 3>> angular_momentum;
  std::optional<double> spin_period;
};

/// Angular momentum L = sum m (r - R) x (v - V) of `members` about the point R moving with V,
/// and the spin period 2 pi I / |L|, I the moment of inertia about the axis of L through R
/// (infinite if L = 0).
struct Spin {
  std::array<double, 3> angular_momentum{0, 0, 0};
  double period = 0.0;
};
Spin spin_about(const Particles& particles, std::span<const std::uint32_t> members,
                const std::array<double, 3>& centre, const std::array<double, 3>& velocity);

/// Mass, centre of mass, mass-weighted velocity and mass per material of `members`;
/// with `spin`, also the angular momentum and spin period about the centre of mass
/// (spin_about). mass_fraction is left 0.
GroupSummary summarise_group(const Particles& particles, std::span<const std::uint32_t> members,
                             bool spin = false);

struct GroupTable {
  std::string kind = "clumps";  ///< JSON key of the list: "clumps" or "remnants"
  double total_mass = 0.0, unbound_mass = 0.0;
  std::vector<std::pair<std::string, double>> extra_totals;  ///< e.g. {"escaping_mass", m}
  std::vector<std::int64_t> materials;  ///< the mass_<id> columns
  std::vector<GroupSummary> groups;
};

/// The material IDs present (ascending); empty without MaterialIDs.
std::vector<std::int64_t> materials_present(const Particles& particles);

/// Numbers in the tables: 12 significant digits, "inf"/"nan"; JSON: non-finite as null.
std::string format_number(double v);
std::string format_json_number(double v);

std::string format_tsv(const GroupTable& table);
std::string format_json(const GroupTable& table);

}  // namespace sph::analysis
