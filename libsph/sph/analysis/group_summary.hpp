#pragma once
// Properties of a set of particles (a clump or a remnant) and the tables `analyze clumps` and
// `analyze remnants` print (PRODUCT.md "Output formats", a contract: columns are only ever
// added at the end). TSV: `id n_particles mass mass_fraction x y z vx vy vz`, then
// `mass_<material_id>` for every material in the snapshot (ascending ID), then, for remnants,
// `spin_period L_x L_y L_z axis_b_over_a axis_c_over_a volume_alpha volume_hull radius_equiv
// bulk_density` (the shape columns: remnant_shape.hpp; nan where no shape was computed).
// JSON: {"total_mass", "unbound_mass", [extra totals], "clumps"|"remnants": [{same keys}]},
// largest first; a remnant's JSON adds `axis_a axis_b axis_c` (unit 3-vectors, null where
// undefined), `surface_area_alpha` and `alpha_radius`. SI units.
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "sph/core/particles.hpp"

namespace sph::analysis {

/// A remnant's shape (remnant_shape.hpp says how each number is measured). NaN = undefined
/// (fewer than 4 particles, all coplanar, no closed alpha shape).
struct GroupShape {
  double axis_b_over_a = std::numeric_limits<double>::quiet_NaN();
  double axis_c_over_a = std::numeric_limits<double>::quiet_NaN();
  /// Unit principal axes of the second-moment tensor, longest (a) first; the component of
  /// largest magnitude of each is positive.
  std::array<std::array<double, 3>, 3> axes{{{NAN, NAN, NAN}, {NAN, NAN, NAN}, {NAN, NAN, NAN}}};
  double volume_alpha = std::numeric_limits<double>::quiet_NaN();        ///< m^3, offset by t
  double volume_hull = std::numeric_limits<double>::quiet_NaN();         ///< m^3, offset by t
  double surface_area_alpha = std::numeric_limits<double>::quiet_NaN();  ///< m^2, through centres
  double radius_equiv = std::numeric_limits<double>::quiet_NaN();  ///< (3 V_alpha / 4 pi)^(1/3)
  double bulk_density = std::numeric_limits<double>::quiet_NaN();  ///< M / V_alpha
  double spacing = std::numeric_limits<double>::quiet_NaN();       ///< typical spacing d, m
  double alpha_radius = std::numeric_limits<double>::quiet_NaN();  ///< m
  /// The offset t of both volumes: half the alpha surface particles' cells, per unit area.
  double surface_offset = std::numeric_limits<double>::quiet_NaN();
  /// The volumes enclosed by the surfaces through the particle centres (before the offset).
  double volume_alpha_centres = std::numeric_limits<double>::quiet_NaN();
  double volume_hull_centres = std::numeric_limits<double>::quiet_NaN();
  double surface_area_hull = std::numeric_limits<double>::quiet_NaN();  ///< m^2, through centres
};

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
  /// Remnants only, when computed (remnant_shape.hpp).
  std::optional<GroupShape> shape;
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
  std::vector<std::int64_t> materials;                       ///< the mass_<id> columns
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
