#pragma once
// `analyze clumps`: friends-of-friends clumps (fof.hpp) as a catalogue, most massive first.
// Clumps with fewer than `min_particles` particles (default 2: a lone particle is not a clump)
// are not listed; their mass is the catalogue's unbound_mass ("in no clump").
#include <cstdint>
#include <span>
#include <vector>

#include "sph/analysis/fof.hpp"
#include "sph/analysis/group_summary.hpp"

namespace sph::analysis {

struct ClumpCatalogue {
  GroupTable table;                    ///< kind "clumps"
  std::vector<std::int64_t> clump_id;  ///< per particle: 1 = most massive, 0 = in no clump
  /// Members of each listed clump (particle indices, ascending), in table order.
  std::vector<std::vector<std::uint32_t>> members;
};

/// Needs Coordinates, Masses and (for a relative rule) SmoothingLengths; Velocities and
/// MaterialIDs are used when present. Ties in mass are broken by size, then by the smallest
/// ParticleID (or index), so that the catalogue does not depend on particle order.
/// `linkable` (one flag per particle, or empty: all): only flagged particles link; the others
/// are alone (and so in no clump with min_particles >= 2). Fragments of a broken solid are the
/// clumps of its particles that are not fully damaged (`analyze clumps --max-damage`).
ClumpCatalogue find_clumps(const Particles& particles, const LinkRule& rule,
                           std::size_t min_particles = 2,
                           std::span<const std::uint8_t> linkable = {});

}  // namespace sph::analysis
