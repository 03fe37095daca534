#pragma once
// Self-gravity: tree code with quadrupole moments, walked once per group of particles, and a
// direct-summation reference that shares the same softening.
//
// Tree (Barnes & Hut 1986, with groups as in Barnes 1990 and GADGET-2): the octree of
// sph/tree/octree.hpp over Morton-ordered particles, each node with its mass, centre of mass
// and traceless quadrupole Q_ab = sum m (3 x_a x_b - |x|^2 delta_ab) about it (the dipole
// vanishes there). For a sink group G (its tight box B_G) a node N of size l (longest side of
// its tight box) at distance r (from N's centre of mass to the nearest point of B_G) is used
// as a multipole when
//   geometric:  l < theta r                                       (Barnes & Hut 1986)
//   relative:   G M l^2 / r^4 <= alpha |a_old|_min(G)              (Springel 2005, eq. 18)
//               (only when alpha > 0 and old accelerations are given; both must hold)
//   separated:  the boxes of N and G do not overlap and are farther apart than the largest
//               softening support among both, so the multipole's Newtonian form is exact
//               in the softening (kernel-softened forces are Newtonian beyond H).
// Otherwise it is opened; opened leaves interact particle by particle with kernel softening.
// The multipole field (Phi = -G [M/r + r.Q.r / (2 r^5)]):
//   a = -G M r/r^3 + G [Q r / r^5 - 5/2 (r.Q.r) r / r^7].
//
// Potentials are specific (J/kg), negative, zero at infinity, without the self-term; the
// potential energy is E = 1/2 sum_i m_i Phi_i.
#include <cstdint>
#include <span>

#include "sph/core/constants.hpp"
#include "sph/core/particles.hpp"

namespace sph::gravity {

enum class GravityMode { direct, tree };

enum class SofteningKind {
  fixed,         ///< one Plummer-equivalent epsilon: Wendland C2 shape with H = 3 epsilon
                 ///< (same central potential -1/epsilon as a Plummer sphere); 0 = Newtonian
  cubic_spline,  ///< per particle, the M4 kernel with H = gamma_cubic_spline h
  wendland_c2,   ///< per particle, Wendland C2 with H = gamma_wendland_c2 h
};

/// How a pair's softening support comes from the two particles' (symmetric either way, so the
/// pair forces are equal and opposite: momentum is conserved by direct summation).
enum class PairSoftening { max, mean };

struct GravityConfig {
  GravityMode mode = GravityMode::tree;
  /// Geometric opening angle. 0.5 gives an RMS relative acceleration error below 1e-3 on a
  /// uniform sphere, a Plummer sphere and two separated bodies (tests/validation/gravity.cpp).
  double theta = 0.5;
  /// Relative (acceleration-based) criterion, GADGET-2's ErrTolForceAcc; 0 = off.
  double relative_alpha = 0.0;
  SofteningKind softening = SofteningKind::wendland_c2;
  PairSoftening pair = PairSoftening::max;
  double epsilon = 0.0;  ///< m, Plummer-equivalent, for SofteningKind::fixed
  double G = constants::G;
  std::uint32_t leaf_size = 16;   ///< octree leaves
  std::uint32_t group_size = 32;  ///< sink groups (merged subtrees, octree.hpp)
};

struct GravityResult {
  double potential_energy = 0;              ///< J, 1/2 sum m_i Phi_i
  std::uint64_t particle_interactions = 0;  ///< sink-source pairs summed directly
  std::uint64_t multipole_interactions = 0; ///< sink-node pairs
  double seconds_tree = 0;                  ///< build and moments
  double seconds_walk = 0;                  ///< walk and sums (or direct sums)
};

/// Gravitational acceleration (m/s^2) and specific potential (J/kg) of every particle.
/// `h` is the SPH smoothing length (ignored for SofteningKind::fixed; may then be empty).
/// `previous_acc` (optional) feeds the relative criterion; without it only the geometric
/// one is used (as GADGET-2 does for the first step). `potential_out` may be empty.
/// For the tree mode, positions should be in Morton order (sph::sort_by_morton) for speed;
/// results do not depend on the order beyond round-off.
GravityResult compute_gravity(ConstVec3Span position, std::span<const double> mass,
                              std::span<const double> h, const GravityConfig& config,
                              Vec3Span acc_out, std::span<double> potential_out,
                              ConstVec3Span previous_acc = {});

/// Plummer-equivalent softening length of particle i's softening (same central potential
/// -G m / epsilon): epsilon = H/3 for Wendland C2, H/2.8 for the cubic spline (central
/// potential -1.4/h_PM, Price & Monaghan 2007).
double plummer_equivalent_softening(const GravityConfig& config, double h);

/// Gravity time-step criterion dt_i = sqrt(2 eta epsilon_i / |a_i|) (Springel 2005, GADGET-2
/// eq. 34; SWIFT's gravity_compute_timestep_self, eta = 0.025), epsilon the Plummer-equivalent
/// softening; returns the minimum over particles (infinity if all a = 0).
double gravity_time_step(ConstVec3Span acc, std::span<const double> h, const GravityConfig& config,
                         double eta = 0.025);

}  // namespace sph::gravity
