#pragma once
// The far field of the fast multipole method (Dehnen 2000, 2002) over the step's octree: the
// cells' multipoles to order P about their centres of mass, a dual-tree walk that pairs cells
// (mutual: each pair is found once, both cells receive their share), cell-cell interactions
// (M2L) into local expansions, local-to-local down the tree and evaluation at the particles.
// What the walk leaves are pairs of leaves, summed particle by particle (with the softening
// and grad-h terms) by the caller, gravity.cpp.
//
// Two cells A, B are well separated, and interact through their expansions, when
//   b_A + b_B < theta |z_A - z_B|   (Dehnen 2002, eq. 13; b the radius about the centre z of
//                                     a sphere holding the cell's particles)
// and their boxes are farther apart than the largest support among both (the Newtonian
// expansion is then exact in the softening and no grad-h pair term is missed). Otherwise the
// cell with the larger b is split (ties: the lower node index), until two leaf cells remain
// (nodes of at most `leaf_size` particles; Opening below adds the accuracy criterion).
//
// Determinism: the walk's first levels are unrolled into a fixed number of independent calls
// (not one set by the thread count), walked in parallel and joined in their order; each cell
// then sums its own list in that order, so the result does not depend on the thread count.
#include <cstdint>
#include <span>
#include <vector>

#include "sph/core/particles.hpp"
#include "sph/tree/octree.hpp"

namespace sph::gravity::fmm {

/// Highest and lowest expansion order offered (the order of the multipoles and of the local
/// expansions; the force error falls roughly as theta^order).
inline constexpr int min_order = 1, max_order = 6;

/// The leaf-cell pairs left to the particle sums: `cells` the leaf cells (node indices, in
/// particle order); the cells near cells[l] are near_cell[near_offset[l] .. near_offset[l+1])
/// (node indices), itself among them.
struct NearLists {
  std::vector<std::uint32_t> cells, near_offset, near_cell;
};

struct FarField {
  NearLists near;
  std::uint64_t cell_interactions = 0;  ///< M2L pairs (each counted once, as mutual)
};

/// How cells are paired. Geometric: (b_A + b_B) < theta |z_A - z_B|. With `accuracy` > 0 and
/// the previous step's accelerations, also the adaptive criterion of SWIFT (Dehnen 2014,
/// Comput. Astrophys. Cosmol. 1, 1, sec. 3.2, as SWIFT's gravity_M2L_accept has it): the
/// estimated force error of the order-p interaction,
///   E_AB = 8 max(b_A, b_B)/(b_A + b_B) G M_B (b_A + b_B)^p / r^(p+2),
/// at most `accuracy` times the smallest previous |a| in A, and the same seen from B (the walk
/// is mutual). E_AB is SWIFT's estimate with each multipole power P_n at its bound M b^n.
struct Opening {
  double theta = 0.5;
  int order = 4;
  std::uint32_t leaf_size = 64;
  double accuracy = 0;  ///< 0: geometric only
  double G = 1;
  ConstVec3Span previous_acc;  ///< empty: geometric only
};

/// The far field of every particle marked in `active` (empty: all) with the opening and order
/// of `opening` (order in [min_order, max_order]), written without G into `acc` and `phi` for
/// the active particles (the others' entries are left alone), and the leaf-cell pairs left to
/// the particle sums. The fmm's leaf cells are the tree's nodes of at most `leaf_size`
/// particles (or its leaves). The tree must be built over `position` with the particles' reach
/// as its radius (factor 1), as gravity.cpp builds it.
FarField far_field(const tree::Octree& tree, ConstVec3Span position, std::span<const double> mass,
                   const Opening& opening, std::span<const std::uint8_t> active, Vec3Span acc,
                   std::span<double> phi);

}  // namespace sph::gravity::fmm
