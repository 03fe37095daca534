#include "sph/physics/strength/strength.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "sph/kernels/kernel_dispatch.hpp"
#include "sph/kernels/kernel_eval.hpp"
#include "sph/physics/fracture/fracture.hpp"
#include "sph/physics/hydro/pair_terms.hpp"
#include "sph/physics/strength/pair_terms.hpp"
#include "sph/physics/strength/tensor.hpp"
#include "sph/physics/strength/yield.hpp"
#include "sph/tree/boundary.hpp"
#include "sph/tree/compact.hpp"
#include "sph/tree/octree.hpp"

// gcc vectorises the kernel sums under `omp simd`; clang 14 cannot (the kernel's polynomial
// branches) and warns, so it gets no pragma (as in physics/hydro/forces.cpp).
#if defined(__clang__)
#define SPH_STRENGTH_SIMD(...)
#else
#define SPH_STRENGTH_SIMD(...) _Pragma(#__VA_ARGS__)
#endif

namespace sph::physics {
namespace {

// The largest gain 1/sigma_min(M) a kernel-gradient correction may have (pair_terms.hpp): 1
// inside a body, 2-3.3 in its outer shells, 3.1-4.3 at the surface particles of an FCC ball
// (sigma_min(M) 0.32-0.5). Beyond it the particle has too few solid neighbours for a moment
// matrix and keeps the plain gradient. The gain multiplies the particle's elastic signal
// speed: its modes are that much faster, and without it the spinning ball of
// tests/validation/strength_elastic.cpp grew stress exponentially at CFL 0.15.
constexpr double max_correction_gain = 4.0;

// Per-particle arrays of the stage, kept across steps (as the density's interface scratch) so
// that a step does not allocate ~250 bytes per particle anew.
struct Scratch {
  std::vector<std::uint8_t> solid, elastic, staged;
  std::vector<double> c_long, H_inv, dW_norm, gain;
  std::vector<Eigen::Matrix3d> C, T, R;       // correction, S C/(Omega rho^2), artificial stress
  std::vector<Eigen::Matrix3d> L_mid;         // the staged particles' velocity gradients
  std::vector<Eigen::Matrix3d> sigma_smooth;  // the kernel-smoothed stress (artificial stress)
};
Scratch& scratch() {
  static thread_local Scratch s;
  return s;
}

// x_i - x_j as a vector, minimum image on periodic axes.
inline Eigen::Vector3d separation(double dx, double dy, double dz, const tree::Boundary& b) {
  return {tree::wrap_separation(dx, b.periodic[0], b.length[0]),
          tree::wrap_separation(dy, b.periodic[1], b.length[1]),
          tree::wrap_separation(dz, b.periodic[2], b.length[2])};
}

// r^2 from (xi, yi, zi) to each of the nc gathered candidates, kept where below the support
// (H_i^2, or with PairSupport max(H_i^2, H_j^2)) and not zero (i itself), else -1: the
// first, vectorised pass of both walks, before tree::compact_between.
template <bool PairSupport>
void squared_separations(double xi, double yi, double zi, const double* gx, const double* gy,
                         const double* gz, const double* gH2, std::size_t nc, double Hi2,
                         const tree::Boundary& b, double* tr2) {
  const bool px = b.periodic[0], py = b.periodic[1], pz = b.periodic[2];
  const double Lx = b.length[0], Ly = b.length[1], Lz = b.length[2];
#pragma omp simd
  for (std::size_t k = 0; k < nc; ++k) {
    const double dx = tree::wrap_separation(xi - gx[k], px, Lx);
    const double dy = tree::wrap_separation(yi - gy[k], py, Ly);
    const double dz = tree::wrap_separation(zi - gz[k], pz, Lz);
    const double r2 = dx * dx + dy * dy + dz * dz;
    const double support2 = PairSupport ? std::max(Hi2, gH2[k]) : Hi2;
    tr2[k] = (r2 < support2 && r2 != 0) ? r2 : -1.0;
  }
}

template <class K>
StrengthStats run(Particles& p, tree::NeighbourSearch& search, const StrengthConfig& cfg,
                  const SolidMaterials& solids, const HydroConfig& hydro,
                  std::span<const std::uint8_t> active, std::span<double> stress_dt,
                  std::span<const double> step_length, bool staged_work, const HaloSync* sync) {
  const std::size_t n = p.size();
  const Particles& cp = p;
  const auto x = cp.vec(Field::position);
  const auto v = cp.vec(Field::velocity);
  const auto m = cp.real(Field::mass);
  const auto h = cp.real(Field::smoothing_length);
  const auto rho = cp.real(Field::density);
  const auto P = cp.real(Field::pressure);
  const auto c = cp.real(Field::sound_speed);
  const auto omega = cp.real(Field::grad_h);
  const auto mat = cp.integer(Field::material_id);
  auto a = p.vec(Field::acceleration);
  auto du = p.real(Field::internal_energy_rate);
  auto vsig = p.real(Field::signal_velocity);
  const TensorSpans S(p, Field::deviatoric_stress);
  const TensorSpans dS(p, Field::deviatoric_stress_rate);
  // Staged S (core/fields.hpp): its step's beginning and the half-step velocities.
  if (!step_length.empty() && step_length.size() != n)
    throw std::invalid_argument("compute_strength: one step length per particle");
  const bool with_steps = !step_length.empty();
  const ConstVec3Span vh = with_steps ? cp.vec(Field::velocity_half) : ConstVec3Span{};
  const TensorSpans S_begin(p,
                            with_steps ? Field::deviatoric_stress_half : Field::deviatoric_stress);
  const tree::Boundary& boundary = search.boundary();
  if (!active.empty() && active.size() != n)
    throw std::invalid_argument(
        "compute_strength: the active mask must have one entry per particle");
  if (!stress_dt.empty() && stress_dt.size() != n)
    throw std::invalid_argument("compute_strength: one stress time step per particle");

  // With [fracture], the stress the forces see is the damaged one (fracture.hpp); the factor
  // is exactly 1 without, so that nothing changes.
  const std::span<const double> damage =
      cp.has(Field::damage) ? cp.real(Field::damage) : std::span<const double>{};
  auto stress_factor = [&](std::size_t i) {
    return damage.empty() ? 1.0 : stress_damage_factor(cfg.yield_model, damage[i]);
  };

  // Per particle, once: solid or not, the kernel factors, and the artificial stress.
  Scratch& sc_ = scratch();
  std::vector<std::uint8_t>&solid = sc_.solid, &elastic = sc_.elastic;
  std::vector<double>&c_long = sc_.c_long, &H_inv = sc_.H_inv, &dW_norm = sc_.dW_norm,
  &gain = sc_.gain;
  std::vector<Eigen::Matrix3d>&C = sc_.C, &T = sc_.T, &R = sc_.R;
  const bool art = cfg.artificial_stress > 0;
  solid.resize(n);
  H_inv.resize(n);
  dW_norm.resize(n);
  R.resize(art ? n : 0);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    const SolidEntry& e = solids[mat[i]];
    solid[i] = e.solid ? 1 : 0;
    H_inv[i] = 1.0 / (K::gamma * h[i]);
    dW_norm[i] = K::norm * kernels::detail::ipow<K::dim + 1>(H_inv[i]);
  }
  // Gray et al. (2001): f_ij = W(r_ij)/W(dp), dp the mean spacing, dp = h/eta (h = eta
  // (m/rho)^(1/d)); with each particle's own h, averaged over the pair (symmetric).
  const double w_spacing = K::f(1.0 / (hydro.eta * K::gamma));
  constexpr int art_power = 4;

  search.update_support(h, K::gamma);
  const bool px = boundary.periodic[0], py = boundary.periodic[1], pz = boundary.periodic[2];
  const double Lx = boundary.length[0], Ly = boundary.length[1], Lz = boundary.length[2];

  auto group_has_solid = [&](const tree::Node& grp) {
    for (std::uint32_t i = grp.first; i < grp.last; ++i)
      if (solid[i]) return true;
    return false;
  };
  bool any_active_solid = [&] {
    for (std::size_t i = 0; i < n; ++i)
      if (solid[i] && (active.empty() || active[i])) return true;
    return false;
  }();
  // Over ranks, the run's: a rank whose own solids all wait still makes their C for the
  // others' halos.
  if (sync) any_active_solid = sync->max(any_active_solid ? 1.0 : 0.0) > 0;

  // Pass 1: every solid's kernel-gradient correction C_i = M_i^-T (pair_terms.hpp), from its
  // solid neighbours within H_i; the pass below needs its neighbours' C_j too, so it is made
  // for all solids, not only the active ones. On the same walk, each active solid's velocity
  // gradient and its staged S (core/fields.hpp): with a step dt_i, from the half-step
  // velocities at the step's middle, x_ij - (dt_i/2) v_ij (with the moment matrix there, so
  // that L is exact for a linear field, a rigid rotation included), and S = Q S_b Q^T +
  // dt 2G dev(eps_dot) (objective_stress_update); without a step (a run's first call), the
  // rate of the current velocities and S as it is.
  const bool correct = cfg.velocity_gradient_correction;
  C.assign(n, Eigen::Matrix3d::Identity());
  gain.assign(n, 1.0);
  std::vector<std::uint8_t>& staged = sc_.staged;
  staged.assign(n, 0);
  std::vector<Eigen::Matrix3d>& L_mid = sc_.L_mid;
  L_mid.resize(with_steps ? n : 0);
  std::size_t uncorrected = 0;
  if (any_active_solid) {
#pragma omp parallel reduction(+ : uncorrected)
    {
      std::vector<std::uint32_t> cand, stack, keep, gj;
      std::vector<double> gx, gy, gz, gm, tr2, rr, gvx, gvy, gvz;
      const auto ng = static_cast<std::int64_t>(search.group_count());
#pragma omp for schedule(dynamic, 8)
      for (std::int64_t g = 0; g < ng; ++g) {
        const tree::Node& grp = search.group(static_cast<std::size_t>(g));
        if (!group_has_solid(grp)) continue;
        if (!correct && !tree::any_marked(grp, active)) continue;
        search.candidates(static_cast<std::size_t>(g), tree::NeighbourMode::gather, cand, stack);
        // The group's solid candidates gathered once (positions, masses).
        gx.clear(), gy.clear(), gz.clear(), gm.clear(), gj.clear();
        gvx.clear(), gvy.clear(), gvz.clear();
        for (const std::uint32_t j : cand) {
          if (!solid[j]) continue;
          gx.push_back(x.x[j]);
          gy.push_back(x.y[j]);
          gz.push_back(x.z[j]);
          gm.push_back(m[j]);
          gj.push_back(j);
          if (with_steps) {
            gvx.push_back(vh.x[j]);
            gvy.push_back(vh.y[j]);
            gvz.push_back(vh.z[j]);
          }
        }
        const std::size_t nc = gx.size();
        tr2.resize(nc);
        rr.resize(nc);
        keep.resize(nc + tree::compact_slack);
        for (std::uint32_t i = grp.first; i < grp.last; ++i) {
          if (!solid[i]) continue;
          const bool is_active = active.empty() || active[i];
          if (!correct && !is_active) continue;
          const double Hi2 = K::gamma * K::gamma * h[i] * h[i];
          const double xi = x.x[i], yi = x.y[i], zi = x.z[i];
          squared_separations<false>(xi, yi, zi, gx.data(), gy.data(), gz.data(), nullptr, nc, Hi2,
                                     boundary, tr2.data());
          const std::size_t nk = tree::compact_between(
              tr2.data(), nc, 0.0, std::numeric_limits<double>::infinity(), keep.data());
          for (std::size_t t = 0; t < nk; ++t) rr[t] = std::sqrt(tr2[keep[t]]);
          const std::uint32_t* kp = keep.data();
          const double* r_ = rr.data();
          const double Hinv_i = H_inv[i];
          const double f = -dW_norm[i] / rho[i];
          if (correct) {
            // M = sum_j (m_j/rho_i) (x_j - x_i) (x) grad_i W = -(1/rho_i) sum_j m_j (dW/dr / r)
            // d (x) d, d = x_i - x_j: symmetric, six sums.
            double sxx = 0, syy = 0, szz = 0, sxy = 0, sxz = 0, syz = 0;
            SPH_STRENGTH_SIMD(omp simd reduction(+ : sxx, syy, szz, sxy, sxz, syz))
            for (std::size_t t = 0; t < nk; ++t) {
              const std::size_t k = kp[t];
              const double dx = tree::wrap_separation(xi - gx[k], px, Lx);
              const double dy = tree::wrap_separation(yi - gy[k], py, Ly);
              const double dz = tree::wrap_separation(zi - gz[k], pz, Lz);
              const double w = gm[k] * K::df(r_[t] * Hinv_i) / r_[t];
              sxx += w * dx * dx;
              syy += w * dy * dy;
              szz += w * dz * dz;
              sxy += w * dx * dy;
              sxz += w * dx * dz;
              syz += w * dy * dz;
            }
            Eigen::Matrix3d M;
            M << f * sxx, f * sxy, f * sxz,  //
                f * sxy, f * syy, f * syz,   //
                f * sxz, f * syz, f * szz;
            const double g_i = kernel_gradient_correction(M, K::dim, max_correction_gain, C[i]);
            if (g_i > 0)
              gain[i] = std::max(g_i, 1.0);
            else
              ++uncorrected;
          }
          if (!is_active) continue;
          const double dt = step_length.empty() ? 0.0 : step_length[i];
          // L_raw = sum_j m_j dW_i v_ij (x) d and, at the step's middle, its own moment matrix.
          Eigen::Matrix3d L_raw = Eigen::Matrix3d::Zero(), M_mid = Eigen::Matrix3d::Zero();
          if (dt > 0) {
            // Fifteen sums over the kept candidates, masked (not skipped) so that they
            // vectorise, as the moment sums above.
            const double half = 0.5 * dt;
            const double vxi = vh.x[i], vyi = vh.y[i], vzi = vh.z[i];
            double l00 = 0, l01 = 0, l02 = 0, l10 = 0, l11 = 0, l12 = 0, l20 = 0, l21 = 0, l22 = 0;
            double mxx = 0, myy = 0, mzz = 0, mxy = 0, mxz = 0, myz = 0;
            SPH_STRENGTH_SIMD(omp simd reduction(+ : l00, l01, l02, l10, l11, l12, l20, l21, l22, \
                                                     mxx, myy, mzz, mxy, mxz, myz))
            for (std::size_t t = 0; t < nk; ++t) {
              const std::size_t k = kp[t];
              const double vx = vxi - gvx[k], vy = vyi - gvy[k], vz = vzi - gvz[k];
              const double dx = tree::wrap_separation(xi - gx[k], px, Lx) - half * vx;
              const double dy = tree::wrap_separation(yi - gy[k], py, Ly) - half * vy;
              const double dz = tree::wrap_separation(zi - gz[k], pz, Lz) - half * vz;
              const double r = std::sqrt(dx * dx + dy * dy + dz * dz);
              const bool in = r * Hinv_i < 1 && r > 0;
              const double rs = in ? r : 1.0;
              const double w = in ? gm[k] * K::df(rs * Hinv_i) / rs : 0.0;
              l00 += w * vx * dx, l01 += w * vx * dy, l02 += w * vx * dz;
              l10 += w * vy * dx, l11 += w * vy * dy, l12 += w * vy * dz;
              l20 += w * vz * dx, l21 += w * vz * dy, l22 += w * vz * dz;
              mxx += w * dx * dx, myy += w * dy * dy, mzz += w * dz * dz;
              mxy += w * dx * dy, mxz += w * dx * dz, myz += w * dy * dz;
            }
            L_raw << l00, l01, l02, l10, l11, l12, l20, l21, l22;
            M_mid << f * mxx, f * mxy, f * mxz,  //
                f * mxy, f * myy, f * myz,       //
                f * mxz, f * myz, f * mzz;
          } else {
            const Eigen::Vector3d vi(v.x[i], v.y[i], v.z[i]);
            for (std::size_t t = 0; t < nk; ++t) {
              const std::size_t k = kp[t];
              const std::uint32_t j = gj[k];
              const Eigen::Vector3d d = separation(xi - gx[k], yi - gy[k], zi - gz[k], boundary);
              const double w = gm[k] * K::df(r_[t] * Hinv_i) / r_[t];
              L_raw.noalias() += w * (vi - Eigen::Vector3d(v.x[j], v.y[j], v.z[j])) * d.transpose();
            }
          }
          Eigen::Matrix3d C_L = C[i];
          if (dt > 0 && correct &&
              kernel_gradient_correction(M_mid, K::dim, max_correction_gain, C_L) == 0)
            C_L.setIdentity();
          // L_i = -(1/rho_i) [sum_j m_j dW_i v_ij (x) d] C_i^T (dW_i = dW_norm_i df/r).
          const Eigen::Matrix3d L = f * (L_raw * C_L.transpose());
          const double G = solids[mat[i]].shear_modulus;
          const Eigen::Matrix3d S_b = dt > 0 ? S_begin.get(i) : S.get(i);
          dS.set(i, jaumann_stress_rate(L, S_b, G));
          if (dt > 0) {
            S.set(i, objective_stress_update(L, S_b, G, dt));
            L_mid[i] = L;
            staged[i] = 1;
          }
        }
      }
    }
  }
  // The staged S is the step's result: onto the yield surface, its plastic strain counted,
  // before the forces read it.
  const bool any_staged =
      std::any_of(staged.begin(), staged.end(), [](std::uint8_t s) { return s != 0; });
  if (any_staged)
    limit_stress(p, Field::deviatoric_stress, cfg, solids, staged, /*record_plastic_strain=*/true);
  if (staged_work && any_staged) {
    // On a global step, the work the stress does, staged as S is: du = dt S_mid : eps_dot /
    // (Omega rho) with S_mid = (S_b + S)/2 (after the yield limit: plastic work is heat) and
    // the step's velocity gradient, added to u and its half-step copy, so that the closing
    // kick keeps it. It is the pair heating sum_j m_j v_ij . (S g~_i)/(Omega rho^2) of the
    // force (exactly, for the same velocities and S) evaluated at the step's middle; kicked
    // with the end-of-step velocities instead, the energy of every fast mode drifted by
    // (omega dt)^4/4 of it per step (a 0.5 m elastic plate: 2.8e-3 per period at CFL 0.3).
    // With [fracture] the stress the forces carried is (1 - D) S at both ends: the damage at
    // the step's beginning is D^(1/3)_half - rate dt/2, the kick that made the half value
    // (the fracture stage sets the new rate after this one).
    auto u = p.real(Field::internal_energy);
    auto u_half = p.real(Field::internal_energy_half);
    const bool damaged = cp.has(Field::damage_cuberoot_half) && !damage.empty();
    const std::span<const double> d_half =
        damaged ? cp.real(Field::damage_cuberoot_half) : std::span<const double>{};
    const std::span<const double> d_rate =
        damaged ? cp.real(Field::damage_cuberoot_rate) : std::span<const double>{};
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      if (!staged[i]) continue;
      double factor_begin = stress_factor(i);
      if (damaged) {
        const double d = std::clamp(d_half[i] - 0.5 * step_length[i] * d_rate[i], 0.0, 1.0);
        factor_begin = stress_damage_factor(cfg.yield_model, d * d * d);
      }
      const Eigen::Matrix3d S_mid =
          0.5 * (factor_begin * S_begin.get(i) + stress_factor(i) * S.get(i));
      const double work = step_length[i] * S_mid.cwiseProduct(L_mid[i]).sum() / (omega[i] * rho[i]);
      u[i] += work;
      u_half[i] += work;
    }
  }
  // Over ranks the halos' C, gain and staged S are their owners' (the pass below reads them
  // of every neighbour).
  if (sync) {
    static_assert(sizeof(Eigen::Matrix3d) == 9 * sizeof(double));
    sync->refresh(std::span<double>(C.data()->data(), 9 * n), 9);
    sync->refresh(gain, 1);
    const Field stress[] = {Field::deviatoric_stress};
    sync->refresh_fields(stress);
  }
  // Each active solid's stress-change criterion, dt <= stress_change (|S| + Y)/|dS/dt|.
  if (!stress_dt.empty()) {
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      if (!active.empty() && !active[i]) continue;
      if (!solid[i] || stress_factor(i) == 0) {
        // A fluid, or S that does not act (fully broken rock under von Mises): its rate need
        // not be resolved.
        stress_dt[i] = std::numeric_limits<double>::infinity();
        continue;
      }
      const SolidEntry& e = solids[mat[i]];
      const double change = dS.get(i).norm();
      const double scale =
          S.get(i).norm() +
          (cfg.yield_model == YieldModel::collins ? e.yield_limit : e.yield_strength);
      stress_dt[i] =
          change > 0 ? cfg.stress_change * scale / change : std::numeric_limits<double>::infinity();
    }
  }

  // The solids' signal speed: c_L times the correction's gain (the stress terms' frequencies
  // scale with it). Raising only the shear part, c^2 + gain^2 4 G/(3 rho), was not enough:
  // the spinning ball's energy error rose from 1.4e-5 to 6.5e-4 over a turn and its stress
  // by half as its surface modes grew. Without shear modulus the stress terms carry no
  // modes: c_L = c, and the hydro loop's signal speed stands (G = 0 is the hydro run).
  elastic.assign(n, 0);
  c_long.resize(n);
  T.resize(n);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    if (!solid[i]) continue;
    const Eigen::Matrix3d S_scaled = (stress_factor(i) / (omega[i] * rho[i] * rho[i])) * S.get(i);
    T[i] = S_scaled * C[i];
    if (art) {
      Eigen::Matrix3d sigma = stress_factor(i) * S.get(i);
      sigma.diagonal().array() -= P[i];
      R[i] = sigma;  // the stress itself; smoothed and turned into R below
    }
    // The shear stiffness the forces see: with [fracture] and von Mises, (1 - D) G (the
    // force carries (1 - D) S). Broken rock carries no shear wave: its c_L is c, and an
    // expanding fragment of rubble (rho -> 0, 4G/(3 rho) -> infinity) does not set the step;
    // an impact's ejecta at rho = 3e-3 kg/m^3 had c_L = 3200 km/s and took dt to 1e-7 s.
    const double G = stress_factor(i) * solids[mat[i]].shear_modulus;
    elastic[i] = G > 0 ? 1 : 0;
    c_long[i] = (G > 0 ? gain[i] : 1.0) * longitudinal_sound_speed(c[i], G, rho[i]);
  }

  // The artificial stress from the kernel-smoothed stress, sum_j V_j sigma_j W_ij / sum_j V_j
  // W_ij over the solids within H_i (i included). From each particle's own stress it followed
  // the pressure's response to the lattice's shortest waves, whose force it reweighted until
  // a bulk-modulus-scale mode grew (docs/analysis/artificial_stress_dispersion.py); the
  // smoothed stress carries almost none of those waves.
  if (art) {
    std::vector<Eigen::Matrix3d>& smooth = sc_.sigma_smooth;
    smooth.assign(n, Eigen::Matrix3d::Zero());
#pragma omp parallel
    {
      std::vector<std::uint32_t> cand, stack;
      const auto ng = static_cast<std::int64_t>(search.group_count());
#pragma omp for schedule(dynamic, 8)
      for (std::int64_t g = 0; g < ng; ++g) {
        const tree::Node& grp = search.group(static_cast<std::size_t>(g));
        if (!group_has_solid(grp)) continue;
        search.candidates(static_cast<std::size_t>(g), tree::NeighbourMode::gather, cand, stack);
        for (std::uint32_t i = grp.first; i < grp.last; ++i) {
          if (!solid[i]) continue;
          // The six independent components, summed in candidate order (thread-count free).
          double sxx = 0, syy = 0, szz = 0, sxy = 0, sxz = 0, syz = 0, weight = 0;
          const double Hi_inv2 = H_inv[i] * H_inv[i];
          for (const std::uint32_t j : cand) {
            if (!solid[j]) continue;
            const double q2 =
                separation(x.x[i] - x.x[j], x.y[i] - x.y[j], x.z[i] - x.z[j], boundary)
                    .squaredNorm() *
                Hi_inv2;
            if (q2 >= 1) continue;
            const double w = m[j] / rho[j] * K::f(std::sqrt(q2));
            const Eigen::Matrix3d& sj = R[j];
            sxx += w * sj(0, 0), syy += w * sj(1, 1), szz += w * sj(2, 2);
            sxy += w * sj(0, 1), sxz += w * sj(0, 2), syz += w * sj(1, 2);
            weight += w;
          }
          // weight > 0: i is among its own candidates (W(0) > 0).
          smooth[i] << sxx, sxy, sxz, sxy, syy, syz, sxz, syz, szz;
          smooth[i] /= weight;
        }
      }
    }
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i)
      if (solid[i]) R[i] = artificial_stress(smooth[i], rho[i], cfg.artificial_stress);
    if (sync) sync->refresh(std::span<double>(R.data()->data(), 9 * n), 9);
  }

  // Pass 2: the stress force, its work and the velocity gradient with the corrected kernel
  // gradients g~_i = C_i grad_i W_ij(h_i) and g~_j = C_j grad_i W_ij(h_j) (Bonet & Lok 1999):
  //   a_i += sum_j m_j [S_i/(Omega_i rho_i^2) g~_i + S_j/(Omega_j rho_j^2) g~_j]
  //   du_i -= S_i/(Omega_i rho_i^2) : sum_j m_j v_ij (x) g~_i
  //   L_i   = sum_j (m_j/rho_i) (v_j - v_i) (x) g~_i
  // The pair force stays antisymmetric (momentum exact), the work done by it is exactly the
  // energy the stress rate draws on (the same g~_i in both), and L is exact for a linear
  // field, so that a rigid rotation has no strain rate. The corrected L with the plain force
  // (the force not the gradient of the energy the stress stores) let a spinning elastic ball
  // grow stress exponentially at its second particle shell (e-folding in ~45 steps).
  std::size_t pairs = 0;
#pragma omp parallel reduction(+ : pairs)
  {
    std::vector<std::uint32_t> cand, stack, keep;
    // A group's solid candidates gathered once (positions, H^2), as the hydro loop does; each
    // i keeps those within max(H_i, H_j) in candidate order (tree/compact.hpp).
    std::vector<std::uint32_t> sc;
    std::vector<double> gx, gy, gz, gH2, tr2;
    const auto ng = static_cast<std::int64_t>(search.group_count());
#pragma omp for schedule(dynamic, 8)
    for (std::int64_t g = 0; g < ng; ++g) {
      const tree::Node& grp = search.group(static_cast<std::size_t>(g));
      if (!tree::any_marked(grp, active)) continue;
      sc.clear();
      if (group_has_solid(grp)) {
        search.candidates(static_cast<std::size_t>(g), tree::NeighbourMode::symmetric, cand, stack);
        for (const std::uint32_t j : cand)
          if (solid[j]) sc.push_back(j);
      }
      const std::size_t nc = sc.size();
      gx.resize(nc);
      gy.resize(nc);
      gz.resize(nc);
      gH2.resize(nc);
      tr2.resize(nc);
      keep.resize(nc + tree::compact_slack);
      for (std::size_t k = 0; k < nc; ++k) {
        const std::uint32_t j = sc[k];
        gx[k] = x.x[j];
        gy[k] = x.y[j];
        gz[k] = x.z[j];
        const double Hj = K::gamma * h[j];
        gH2[k] = Hj * Hj;
      }
      for (std::uint32_t i = grp.first; i < grp.last; ++i) {
        if (!active.empty() && !active[i]) continue;
        if (!solid[i]) {
          dS.set(i, Eigen::Matrix3d::Zero());
          continue;
        }
        const double Hi = K::gamma * h[i], Hi2 = Hi * Hi;
        const double xi = x.x[i], yi = x.y[i], zi = x.z[i];
        // r^2 of every solid candidate within the pair support (others and i itself: -1).
        squared_separations<true>(xi, yi, zi, gx.data(), gy.data(), gz.data(), gH2.data(), nc, Hi2,
                                  boundary, tr2.data());
        const std::size_t nk = tree::compact_between(
            tr2.data(), nc, 0.0, std::numeric_limits<double>::infinity(), keep.data());
        pairs += nk;
        const Eigen::Vector3d vi(v.x[i], v.y[i], v.z[i]);
        Eigen::Vector3d acc = Eigen::Vector3d::Zero();
        double heat = 0, vmax = 0;
        for (std::size_t t = 0; t < nk; ++t) {
          const std::size_t k = keep[t];
          const std::uint32_t j = sc[k];
          const Eigen::Vector3d d = separation(xi - gx[k], yi - gy[k], zi - gz[k], boundary);
          const double r = std::sqrt(tr2[k]), r_inv = 1.0 / r;
          // grad_i W(h) = dW/dr(r, h) r_ij / r (as the hydro force loop), corrected.
          const double dWi = dW_norm[i] * K::df(r * H_inv[i]) * r_inv;
          const double dWj = dW_norm[j] * K::df(r * H_inv[j]) * r_inv;
          // S_i/(Omega_i rho_i^2) g~_i = dW_i T_i d with T_i = S_i C_i/(Omega_i rho_i^2).
          const Eigen::Vector3d Td = T[i] * d;
          const Eigen::Vector3d vij = vi - Eigen::Vector3d(v.x[j], v.y[j], v.z[j]);
          Eigen::Vector3d f = dWi * Td + dWj * (T[j] * d);
          // The stress's own work: staged (after pass 1), or in the rate (time bins).
          double e = staged_work ? 0.0 : -dWi * vij.dot(Td);
          if (art) {
            const double fij = 0.5 * (K::f(r * H_inv[i]) + K::f(r * H_inv[j])) / w_spacing;
            const double fn = kernels::detail::ipow<art_power>(fij);
            const Eigen::Vector3d gradW_mean = 0.5 * (dWi + dWj) * d;
            const Eigen::Vector3d fa = fn * ((R[i] + R[j]) * gradW_mean);
            f += fa;
            e -= 0.5 * vij.dot(fa);
          }
          acc += m[j] * f;
          heat += m[j] * e;
          // Only where a shear modulus makes c_L exceed c: a pair without one is the hydro
          // loop's, whose signal speed (computed in another order) must stand bit for bit.
          if (elastic[i] || elastic[j])
            vmax = std::max(vmax, signal_velocity(c_long[i], c_long[j], vij.dot(d) * r_inv));
        }
        a.x[i] += acc.x();
        a.y[i] += acc.y();
        a.z[i] += acc.z();
        du[i] += heat;
        vsig[i] = std::max({vsig[i], vmax, elastic[i] ? 2.0 * c_long[i] : 0.0});
      }
    }
  }
  return {pairs, uncorrected};
}

}  // namespace

StrengthStats compute_strength(Particles& p, tree::NeighbourSearch& search,
                               const StrengthConfig& config, const SolidMaterials& solids,
                               const HydroConfig& hydro, int dimension,
                               std::span<const std::uint8_t> active,
                               std::span<double> stress_time_step,
                               std::span<const double> step_length, bool staged_work,
                               const HaloSync* sync) {
  p.require(Field::deviatoric_stress);
  p.require(Field::deviatoric_stress_rate);
  if (!step_length.empty()) {
    p.require(Field::deviatoric_stress_half);
    p.require(Field::internal_energy_half);
  }
  return kernels::with_kernel(hydro.kernel, dimension, [&](auto kernel) {
    return run<decltype(kernel)>(p, search, config, solids, hydro, active, stress_time_step,
                                 step_length, staged_work, sync);
  });
}

double yield_strength(const SolidEntry& s, YieldModel model, double P, double u, double damage) {
  double Y = s.yield_strength;
  if (model == YieldModel::collins)
    Y = strength::rock_yield({s.cohesion_intact, s.friction_intact, s.yield_limit,
                              s.cohesion_damaged, s.friction_damaged},
                             P, damage);
  return Y * strength::melt_softening(u, s.melt_energy);
}

void limit_stress(Particles& p, Field stress, const StrengthConfig& config,
                  const SolidMaterials& solids, std::span<const std::uint8_t> selected,
                  bool record_plastic_strain) {
  const bool record = record_plastic_strain && p.has(Field::plastic_strain);
  const std::span<double> plastic = record ? p.real(Field::plastic_strain) : std::span<double>{};
  const TensorSpans S(p, stress);
  const auto P = std::as_const(p).real(Field::pressure);
  const auto u = std::as_const(p).real(Field::internal_energy);
  const auto mat = std::as_const(p).integer(Field::material_id);
  // With [fracture]: the Collins yield of damaged rock (its friction branch).
  const std::span<const double> damage =
      p.has(Field::damage) ? std::as_const(p).real(Field::damage) : std::span<const double>{};
  const std::size_t n = p.size();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    if (!selected.empty() && !selected[i]) continue;
    const SolidEntry& e = solids[mat[i]];
    if (!e.solid) {
      for (auto& comp : S.c) comp[i] = 0.0;
      continue;
    }
    // Collins et al.'s strengths bound sqrt(J2) (iSALE's convention, and SWIFT's and
    // miluphcuda's with their parameter sets): the uniaxial equivalent is sqrt(3) Y.
    double Y = yield_strength(e, config.yield_model, P[i], u[i], damage.empty() ? 0.0 : damage[i]);
    if (config.yield_model == YieldModel::collins) Y *= std::sqrt(3.0);
    if (std::isinf(Y)) continue;
    const Eigen::Matrix3d Si = S.get(i);
    const double J2 = strength::second_invariant(Si);
    const double f = strength::yield_factor(J2, Y, config.yield_scaling);
    if (!(f < 1)) continue;
    S.set(i, f * Si);
    // Radial return: the equivalent stress fell by (1 - f) sqrt(3 J2), relaxed by a plastic
    // strain of that over 3 G (Wilkins 1964).
    if (record && e.shear_modulus > 0)
      plastic[i] += (1.0 - f) * std::sqrt(3.0 * J2) / (3.0 * e.shear_modulus);
  }
}

}  // namespace sph::physics
