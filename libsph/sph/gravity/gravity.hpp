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
//               support among both (softening support, and with the grad-h terms also the
//               density kernel's), so the multipole's Newtonian form is exact in the
//               softening (kernel-softened forces are Newtonian beyond H) and no grad-h pair
//               term is missed.
// Otherwise it is opened; opened leaves interact particle by particle. The multipole field
// (Phi = -G [M/r + r.Q.r / (2 r^5)]):
//   a = -G M r/r^3 + G [Q r / r^5 - 5/2 (r.Q.r) r / r^7].
//
// Opened leaves split in two: those only opened by theta or the relative criterion ("far":
// every pair is beyond both supports, so Newtonian) and those within the supports of the
// group ("near"). Each sink splits its near list again, pair by pair: beyond max(R_i, R_j)
// (R the support, or with the grad-h terms the larger of the softening's and the density
// kernel's) a pair is Newtonian; the rest, about the kernel's neighbour number, are compacted
// and summed with softening and grad-h terms. (At 100 neighbours a group's near list holds
// ~1000 particles, of which ~100 are within reach of one sink.)
//
// Potentials are specific (J/kg), negative, zero at infinity, without the self-term; the
// potential energy is E = 1/2 sum_i m_i Phi_i.
//
// Pair softening with per-particle lengths (PairSoftening::average, the default; Price &
// Monaghan 2007, MNRAS 374, 1347, sec. 2.3): phi_ij = [phi(r_ij, h_i) + phi(r_ij, h_j)] / 2, so
//   E = G/2 sum_i sum_{j != i} m_i m_j phi_ij,
//   a_i = -G sum_j m_j [phi'(r_ij, h_i) + phi'(r_ij, h_j)] / 2  r_ij/|r_ij|  + grad-h terms.
// Grad-h terms (their eqs. 26-27; Phantom, GDFORCE): when h_i follows the density
// (rho_i = sum_j m_j W(r_ij, h_i), h_i = eta (m_i/rho_i)^(1/d)), E depends on the positions
// through h as well, and the force that conserves it (the Lagrangian's) adds
//   a_i += -G/2 sum_j m_j [ zeta_i/Omega_i grad_i W_ij(h_i) + zeta_j/Omega_j grad_i W_ij(h_j) ],
//   zeta_i = (dh_i/drho_i) sum_{j != i} m_j d phi(r_ij, h_i)/dh_i,  dh_i/drho_i = -h_i/(d rho_i),
// with W the density loop's kernel and Omega_i = 1 - (dh_i/drho_i) sum_j m_j dW_ij(h_i)/dh_i its
// grad-h factor (Field::grad_h). Derivation, in this file's sign convention: with
// E = G/2 sum_i m_i sum_{j != i} m_j phi(r_ij, h_i) (the double sum is symmetric),
// dE/dx_k|_h = G/2 sum_i m_i sum_j m_j dphi(r_ij,h_i)/dh_i dh_i/dx_k, and
// dh_i/dx_k = (dh_i/drho_i) / Omega_i sum_j m_j grad_i W_ij(h_i) (delta_ik - delta_jk).
// The pair terms are antisymmetric, so momentum is conserved exactly by them. They are
// computed only when the density loop's Omega and rho are passed (GradHTerms); without them
// (gravity without hydro, or hydro with fixed h) h does not change with the positions, the
// terms are exactly zero and the plain average is already the conservative force.
// The self-term (phi(0, h_i), which also changes with h) is left out of E, the potentials
// and zeta alike, so that the force is the gradient of the E reported.
#include <cstdint>
#include <span>
#include <string>

#include "sph/core/constants.hpp"
#include "sph/core/particles.hpp"
#include "sph/kernels/kernel_type.hpp"
#include "sph/tree/octree.hpp"

namespace sph::gravity {

/// direct: all pairs; tree: Barnes-Hut walk per sink group with quadrupoles (above); fmm: the
/// fast multipole method, cell-cell expansions of order `order` (sph/gravity/fmm.hpp), the
/// same near field.
enum class GravityMode { direct, tree, fmm };

enum class SofteningKind {
  fixed,         ///< one Plummer-equivalent epsilon: Wendland C2 shape with H = 3 epsilon
                 ///< (same central potential -1/epsilon as a Plummer sphere); 0 = Newtonian
  cubic_spline,  ///< per particle, the M4 kernel with H = gamma_cubic_spline h
  wendland_c2,   ///< per particle, Wendland C2 with H = gamma_wendland_c2 h
};

/// How a pair's softening comes from the two particles' (symmetric either way, so the pair
/// forces are equal and opposite: momentum is conserved by direct summation).
///   average: phi_ij = [phi(r, H_i) + phi(r, H_j)] / 2 (Price & Monaghan 2007; the only form
///            with the grad-h terms, see above)
///   max, mean: phi(r, H) with H = max(H_i, H_j) or (H_i + H_j)/2 (one evaluation per pair)
/// With fixed softening all three are the same.
enum class PairSoftening { average, max, mean };

struct GravityConfig {
  GravityMode mode = GravityMode::tree;
  /// Geometric opening angle. 0.5 gives an RMS relative acceleration error below 1e-3 on a
  /// uniform sphere, a Plummer sphere and two separated bodies (tests/validation/gravity.cpp).
  double theta = 0.5;
  /// The fmm's adaptive criterion (sph/gravity/fmm.hpp): the target relative acceleration
  /// error of a cell-cell interaction, from the previous accelerations; 0 = geometric only.
  double accuracy = 0.0;
  /// Expansion order of the fmm mode (multipoles and local expansions; 1 to 6).
  int order = 4;
  /// The fmm's leaf cells: tree nodes of at most this many particles (summed pair by pair
  /// with their near cells; larger cells mean fewer cell-cell interactions, more pairs).
  std::uint32_t fmm_leaf_size = 64;
  /// Relative (acceleration-based) criterion, GADGET-2's ErrTolForceAcc; 0 = off.
  double relative_alpha = 0.0;
  SofteningKind softening = SofteningKind::wendland_c2;
  PairSoftening pair = PairSoftening::average;
  double epsilon = 0.0;  ///< m, Plummer-equivalent, for SofteningKind::fixed
  double G = constants::G;
  std::uint32_t leaf_size = 16;   ///< octree leaves
  std::uint32_t group_size = 32;  ///< sink groups (merged subtrees, octree.hpp)
  /// Sink groups whose largest softening support exceeds this times their smallest are split
  /// (tree::split_mixed_groups), so that one wide debris particle does not widen the near
  /// field of its whole group; 0: never.
  double group_split_ratio = tree::default_split_ratio;
};

/// The density loop's h-rho coupling, for the grad-h softening terms (see above). Empty
/// spans: no grad-h terms.
struct GradHTerms {
  std::span<const double> omega;    ///< Omega_i (Field::grad_h)
  std::span<const double> density;  ///< rho_i (Field::density), kg/m^d
  kernels::KernelType kernel = kernels::KernelType::wendland_c2;  ///< the density loop's
  int dimension = 3;  ///< of the density loop (h = eta (m/rho)^(1/d)); 3 only
  bool active() const { return !omega.empty(); }
};

struct GravityResult {
  double potential_energy = 0;               ///< J, 1/2 sum m_i Phi_i
  std::uint64_t particle_interactions = 0;   ///< sink-source pairs summed directly (near + far)
  std::uint64_t near_interactions = 0;       ///< of which from leaves within the supports
  std::uint64_t softened_interactions = 0;   ///< of which within max(R_i, R_j) (all for direct)
  std::uint64_t multipole_interactions = 0;  ///< sink-node pairs (fmm: cell pairs, each once)
  double seconds_tree = 0;                   ///< tree (or its radii, if shared), moments, groups
  double seconds_grad_h = 0;                 ///< the zeta pass of the grad-h terms
  double seconds_walk = 0;  ///< walk and sums (direct sums; fmm: expansions and pair sums)
  /// Tree nodes and particles the tree code's walk held (over MPI ranks: this rank's locally
  /// essential tree and the particles its walks read, its own among them).
  std::uint64_t nodes_held = 0, particles_held = 0;
};

/// Gravitational acceleration (m/s^2) and specific potential (J/kg) of every particle.
/// `h` is the SPH smoothing length (ignored for SofteningKind::fixed; may then be empty).
/// `previous_acc` (optional) feeds the relative criterion; without it only the geometric
/// one is used (as GADGET-2 does for the first step). `potential_out` may be empty.
/// For the tree mode, positions should be in Morton order (sph::sort_by_morton) for speed;
/// results do not depend on the order beyond round-off. `grad_h` (optional) adds the grad-h
/// softening terms; it needs kernel softening with PairSoftening::average, dimension 3, and
/// h, Omega and rho of the density loop (InputError otherwise). `tree` (optional): the step's
/// octree, built over `position` with config.leaf_size; the tree mode then refreshes its
/// radii instead of building one (the same nodes, so the same result bit for bit).
/// `active` (one entry per particle; empty: all): only the particles marked non-zero are
/// sinks (all stay sources, and the grad-h zeta is found for all); the others' acceleration
/// and potential are left untouched and potential_energy sums the active ones only. An
/// active particle's result is bit for bit that of a call for all: the base of individual
/// time steps.
GravityResult compute_gravity(ConstVec3Span position, std::span<const double> mass,
                              std::span<const double> h, const GravityConfig& config,
                              Vec3Span acc_out, std::span<double> potential_out,
                              ConstVec3Span previous_acc = {}, const GradHTerms& grad_h = {},
                              tree::Octree* tree = nullptr,
                              std::span<const std::uint8_t> active = {});

/// What in `config` its solver cannot take, in the scene's key names ("relative_criterion =
/// 0.001 is the tree's; the fmm takes accuracy"), or empty: the fmm's opening angle below 1 and
/// its order in range, each solver's own criterion only. compute_gravity refuses the same.
std::string solver_problem(const GravityConfig& config);

/// The solver in words, for run reports: "tree, opening angle 0.5", "fmm, order 4, opening
/// angle 0.6, leaf cells of 64", "direct summation".
std::string describe(const GravityConfig& config);

/// Plummer-equivalent softening length of particle i's softening (same central potential
/// -G m / epsilon): epsilon = H/3 for Wendland C2, H/2.8 for the cubic spline (central
/// potential -1.4/h_PM, Price & Monaghan 2007).
double plummer_equivalent_softening(const GravityConfig& config, double h);

/// Gravity time-step criterion dt_i = sqrt(2 eta epsilon_i / |a_i|) (Springel 2005, GADGET-2
/// eq. 34; SWIFT's gravity_compute_timestep_self, eta = 0.025), epsilon the Plummer-equivalent
/// softening; returns the minimum over particles (infinity if all a = 0).
double gravity_time_step(ConstVec3Span acc, std::span<const double> h, const GravityConfig& config,
                         double eta = 0.025);
/// The same criterion per particle, into `out` (one entry per particle; infinity where a = 0),
/// for the particles marked in `active` (empty: all); the others' entries are left alone.
void gravity_time_steps(ConstVec3Span acc, std::span<const double> h, const GravityConfig& config,
                        double eta, std::span<double> out,
                        std::span<const std::uint8_t> active = {});

}  // namespace sph::gravity
