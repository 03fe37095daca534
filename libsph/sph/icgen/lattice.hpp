#pragma once
// Regular particle lattices for verification set-ups: the simple cubic lattice (one particle
// per cell, at the cell centre) and the face-centred cubic (close-packed) lattice (four per
// cubic cell of side a, nearest-neighbour distance a/sqrt(2)). A cubic lattice is not a
// minimum-energy arrangement for SPH (VALIDATION.md, Sod); the FCC lattice is the densest
// packing of equal spheres and the more stable choice (Price 2012, sec. 5.4; Phantom's
// "closepacked" set-up).
#include <array>
#include <cstddef>
#include <vector>

namespace sph::icgen {

/// Points in the box [lo, lo + cells * a) per axis. `cells[c]` = 0 along an axis collapses it
/// (coordinate fixed at lo[c]): 1D and 2D lattices for the lower-dimensional tests.
struct LatticeSpec {
  std::array<double, 3> lo{0, 0, 0};
  std::array<std::size_t, 3> cells{1, 1, 1};
  double spacing = 1.0;  ///< cubic cell side a
};

/// One point per cell at its centre: lo + (i + 1/2) a.
std::vector<std::array<double, 3>> cubic_lattice(const LatticeSpec& spec);

/// Four points per cubic cell at (1/4,1/4,1/4) a + {0, (a/2,a/2,0), (a/2,0,a/2), (0,a/2,a/2)},
/// so the lattice is symmetric about the box centre and tiles a periodic box of whole cells.
/// All three axes must have cells > 0.
std::vector<std::array<double, 3>> fcc_lattice(const LatticeSpec& spec);

/// Number density of each lattice: 1/a^d (cubic, d = number of non-collapsed axes), 4/a^3 (FCC).
double cubic_number_density(const LatticeSpec& spec);
double fcc_number_density(const LatticeSpec& spec);

}  // namespace sph::icgen
