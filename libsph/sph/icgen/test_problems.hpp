#pragma once
// Initial conditions of the standard hydrodynamics verification problems (VALIDATION.md,
// "Standard problems"), built as snapshots ready for sphrun: equal-mass (or stated) particles,
// h from the local spacing (h = eta (m/rho)^(1/d), SWIFT's convention, ARCHITECTURE.md), IDs
// 1..N, material 0 (ideal gas; gamma comes from the scene's [materials.0]).
//
//   Sod (1978) shock tube, 1D and 3D: periodic box of length 2 along x, dense state
//     (rho 1, P 1) on [0,1), sparse state (rho 0.125, P 0.1) on [1,2); the density ratio is
//     made by spacing (1D) or by particle number on two FCC lattices with spacings a and 2a
//     (3D, SWIFT's 2 x 0.5 x 0.5 set-up): 8:1 exactly. Two Riemann problems develop, at x = 1
//     and at x = 0 = 2 (mirrored); compare around x = 1.
//   Sedov-Taylor blast, 3D: uniform lattice in the periodic unit box, energy E deposited as
//     internal energy in the central particles with a cubic-spline-weighted profile
//     u_i ~ W(|r_i - c|, h), sum m_i u_i = E exactly, on a cold background u_bg =
//     max(u_i) / energy_contrast.
//   Noh (1987) implosion, 3D: uniform sphere (radius 1, centred at the origin, open
//     boundary), v = -r_hat, P0 via u = P0 / ((gamma - 1) rho0).
//   Random cloud: random positions in the unit sphere, random masses, velocities and internal
//     energies (for conservation tests).
#include <cstddef>
#include <cstdint>
#include <string>

#include "sph/io/snapshot.hpp"

namespace sph::icgen {

enum class LatticeKind { cubic, fcc };
std::string lattice_name(LatticeKind kind);
/// "cubic" or "fcc" (also "closepacked"); throws InputError otherwise.
LatticeKind parse_lattice(const std::string& name);

struct SodSpec {
  int dimension = 1;        ///< 1 or 3
  /// 1D: particles in the dense half [0,1) (a multiple of 8; the sparse half holds
  /// resolution/8). 3D: FCC cells across the 0.5 width of the dense half (even); the dense
  /// half holds 8 n^3 particles and the sparse half n^3.
  std::size_t resolution = 400;
  double gamma = 1.4;       ///< for u = P / ((gamma - 1) rho)
  double rho_left = 1.0, p_left = 1.0;
  double rho_right = 0.125, p_right = 0.1;
  double eta = 1.2348;      ///< h = eta (m/rho)^(1/d); cubic spline 1.2348 -> 48 neighbours in 3D
};
/// The SodSpec whose total particle number is closest to `total` (rounding as stated above).
SodSpec sod_spec_for_particles(int dimension, std::size_t total);
io::Snapshot make_sod(const SodSpec& spec);

struct SedovSpec {
  std::size_t n_side = 16;  ///< lattice cells per unit length (cubic: n^3 particles; fcc: 4 n^3)
  LatticeKind lattice = LatticeKind::cubic;
  double energy = 1.0;      ///< blast energy E
  double rho0 = 1.0;
  double energy_contrast = 1e7;  ///< max(u) / u_background (>= 1e6 by the issue)
  /// Width of the deposit profile in units of the particle's own h.
  double deposit_h_factor = 1.0;
  double eta = 1.2348;
};
SedovSpec sedov_spec_for_particles(std::size_t total, LatticeKind lattice = LatticeKind::cubic);
io::Snapshot make_sedov(const SedovSpec& spec);

struct NohSpec {
  std::size_t n_side = 32;  ///< lattice cells across the diameter 2 of the sphere
  LatticeKind lattice = LatticeKind::fcc;
  double rho0 = 1.0;
  double p0 = 1e-6;
  double gamma = 5.0 / 3.0;
  double speed = 1.0;       ///< |v|, directed to the centre
  double eta = 1.2348;
};
NohSpec noh_spec_for_particles(std::size_t total, LatticeKind lattice = LatticeKind::fcc);
io::Snapshot make_noh(const NohSpec& spec);

struct RandomCloudSpec {
  std::size_t particles = 1000;
  std::uint64_t seed = 1;
  double radius = 1.0;
  double mass = 1.0;        ///< total mass; individual masses vary by +-50 %
  double speed = 0.5;       ///< velocity components uniform in [-speed, speed]
  double u = 1.0;           ///< internal energies uniform in [u/2, 3u/2]
  double eta = 1.2348;
};
io::Snapshot make_random_cloud(const RandomCloudSpec& spec);

}  // namespace sph::icgen
