#pragma once
// The gravitational potential of a remnant's members, at target particles, for the bound-mass
// iteration (remnants.hpp). Two ways, behind one call so that tree gravity
// (sph/gravity/, when committed) can stand in for `direct` at large N:
//   direct:   phi_t = -G sum_{j in members, j != t} m_j / |x_t - x_j|   (Newton, unsoftened;
//             coincident pairs skipped), OpenMP over targets, O(N_targets N_members);
//   monopole: the spherically averaged potential about the members' centre of mass,
//             phi(r) = -G [ M(<r) / r + sum_{r_j >= r} m_j / r_j ]   (shell theorem), exact for a
//             spherically symmetric remnant, O((N_targets + N_members) log N_members).
//             A target's own contribution m_t / r_t is removed.
#include <array>
#include <cstdint>
#include <span>

#include "sph/core/particles.hpp"

namespace sph::analysis {

enum class PotentialMethod { direct, monopole };

/// phi at each target (out[k] for targets[k]), J/kg.
void remnant_potential(ConstVec3Span position, std::span<const double> mass,
                       std::span<const std::uint32_t> members,
                       std::span<const std::uint32_t> targets, std::array<double, 3> centre,
                       PotentialMethod method, double G, std::span<double> out);

/// Membership flags -> sorted index list.
std::vector<std::uint32_t> indices_of(std::span<const std::uint8_t> flag);

}  // namespace sph::analysis
