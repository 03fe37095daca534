#pragma once
// The centre of the densest mass concentration among a set of particles by the shrinking
// sphere of Power et al. 2003 (MNRAS 338, 14, sec. 2.5): start from the centre of mass of all,
// then repeatedly keep the particles within a sphere 2.5% smaller about the last centre and
// take their centre of mass, until fewer than max(min_count, 1% of the set) remain. In a pair
// of bodies it settles on one of them (the more massive one unless they are nearly equal),
// not on their common centre of mass between them.
#include <array>
#include <cstdint>
#include <span>

#include "sph/core/particles.hpp"

namespace sph::analysis {

/// Needs Coordinates and Masses; `members` must not be empty.
std::array<double, 3> shrinking_sphere_centre(const Particles& particles,
                                              std::span<const std::uint32_t> members,
                                              std::size_t min_count = 100);

}  // namespace sph::analysis
