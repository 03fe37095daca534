#pragma once
// `analyze remnants`: gravitationally bound remnants by bound-mass iteration, as miluphcuda's
// aggregates (VALIDATION.md "Impact outcomes"; Schaefer et al. 2016) and the usual giant-impact
// analyses (e.g. Marcus et al. 2009, Carter et al. 2018):
//  1. Seed with the core of the most massive friends-of-friends clump among the particles not
//     yet in a remnant (clumps.hpp, same link rule as `analyze clumps`): its members within
//     the sphere that holds a quarter of their mass about their densest concentration
//     (shrinking_sphere.hpp). A clump may span two bodies joined by a debris bridge.
//  2. From the members, take the mass M, centre of mass R and velocity V.
//  3. Every remaining particle i is a member iff it is bound to the remnant:
//       miluphcuda:        |v_i - V| < sqrt(2 G (M_-i + m_i) / |x_i - R|), the two-body escape
//                          speed with M_-i the members' mass without i;
//       energy (default):  first the miluphcuda fixed point (steps 2-4); then, among its
//                          members only, e_i = |v_i - V|^2 / 2 + phi_members(x_i) < 0, phi
//                          from the members without i (remnant_potential.hpp: direct sum up
//                          to direct_limit particles, else the tree).
//     Why the two stages: with the members' own potential a second body that has begun to
//     join binds the rest of itself, so that a companion flying away on a hit-and-run orbit
//     was absorbed through a tidal bridge, a few particles per iteration (measured on the 1e6
//     giant impact at t = 9968 s: one remnant of 0.9997 for a pair whose two-body energy is
//     positive). The two-body stage counts only the remnant's mass, as a point, so the
//     companion joins only if it is bound to that; the energy stage can only remove.
//  4. Repeat 2-3 until the membership does not change (convergence: the member set is
//     identical in two successive iterations), at most max_iterations in all (then the last
//     set is kept and `converged` is false). With the tree, the energy stage first converges
//     on the cheap monopole potential about R, then goes on with the tree until its own fixed
//     point: the answer is the tree's fixed point, reached in fewer tree evaluations.
//  5. Take the next remnant from what is left (back to 1), until max_remnants are found or no
//     seed clump has min_particles remaining particles. A seed that keeps fewer than
//     min_particles members is dropped.
//  6. merge_bound: a remnant bound to an earlier (larger) one as a pair of point masses
//     (mu |V_a - V_b|^2 / 2 - G M_a M_b / |R_a - R_b| < 0) joins it: the pair will meet again
//     (graze-and-merge rather than hit-and-run).
// Per remnant: mass, fraction of the total, count, mass per material, centre of mass, velocity,
// spin angular momentum and spin period 2 pi I / |L|. unbound_mass is the mass in no remnant;
// escaping_mass is the part of it with positive energy relative to all remnants together
// (point mass M_b at their centre of mass), which leaves the system.
#include <cstdint>
#include <optional>
#include <vector>

#include "sph/analysis/fof.hpp"
#include "sph/analysis/group_summary.hpp"
#include "sph/analysis/remnant_potential.hpp"
#include "sph/core/constants.hpp"

namespace sph::analysis {

enum class BoundCriterion { energy, miluphcuda };

struct RemnantOptions {
  double G = constants::G;
  LinkRule link;                        ///< for the seed clumps
  BoundCriterion criterion = BoundCriterion::energy;
  std::size_t direct_limit = 20000;     ///< direct-sum potentials up to this many particles
  /// Potential method; unset = direct up to direct_limit particles, else the tree.
  std::optional<PotentialMethod> potential;
  /// Tree opening angle: the potential RMS error is 1.2e-4 at 0.7 (3e-5 at 0.5; measured in
  /// tests/validation/remnants.cpp), far below what decides a particle's binding.
  double opening_angle = 0.7;
  std::size_t min_particles = 10;
  std::size_t max_remnants = 10;
  int max_iterations = 100;
  bool merge_bound = true;
};

struct RemnantResult {
  GroupTable table;                       ///< kind "remnants", extra total "escaping_mass"
  std::vector<std::int64_t> remnant_id;   ///< per particle: 1 = most massive, 0 = none
  std::vector<int> iterations;            ///< iterations each remnant took
  bool converged = true;
  PotentialMethod method = PotentialMethod::direct;
};

/// Needs Coordinates, Velocities, Masses and SmoothingLengths (for the seed clumps).
RemnantResult find_remnants(const Particles& particles, const RemnantOptions& options = {});

}  // namespace sph::analysis
