// div v and curl v from physics::compute_density for linear velocity fields v = A x, and the
// Balsara switch (pair_terms.hpp) they drive (issue 27).
//
// What the discretisation error is here. For v = A x the estimates are
//   div v_i = sum_ab A_ab M_ba,  (curl v_i)_a = eps_abc A_cd M_db,
//   M_ab = -1/(Omega_i rho_i) sum_j m_j (x_ij)_a (grad_i W_ij)_b,  grad_i W_ij = W' x_ij / r,
// and the exact values need M = I (continuum: -int x_a d_b W = delta_ab). Two facts follow:
//  1. tr M = 3 for ANY particle arrangement: with rho_i = sum_j m_j W and
//     Omega_i = 1 + h/(3 rho) sum_j m_j dW/dh, dW/dh = -(3 W + r W')/h, one has
//     Omega_i rho_i = -(1/3) sum_j m_j r_ij W'_ij, and tr M = -sum m r W' / (Omega rho) = 3.
//     So an isotropic expansion A = a I gives div v = 3a exactly, and curl v = 0 exactly
//     (v_ij x x_ij = a x_ij x x_ij = 0), at every particle, the free surface included.
//  2. Where i's neighbours within H_i form a cubic lattice about i (a lattice particle more than
//     H_i from every face), reflection and axis-permutation symmetry make M diagonal with equal
//     entries, and by 1 equal to 1: M = I, the discretisation error is zero, and div v = tr A,
//     curl v = |(A_zy - A_yz, A_xz - A_zx, A_yx - A_xy)| for every A.
// What remains is round-off: |error| <= ~N * 10 eps * |A| * tr|M| with N ~ 100 neighbours and
// tr|M| = 3 (the sum of |terms| normalised as M), i.e. ~7e-13 |A|; the tolerance is
// 1e-11 |A|_max, an order of magnitude above that worst case. These identities hold only with
// the grad-h Omega_i in the normalisation (rho alone leaves tr M = 3 Omega): the tests assert
// that Omega differs from 1 on their sets by far more than the tolerance.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <random>

#include "sph/core/particles.hpp"
#include "sph/physics/hydro/density.hpp"
#include "sph/physics/hydro/pair_terms.hpp"
#include "sph/scene/scene.hpp"
#include "sph/tree/neighbour_search.hpp"
#include "support/independent_sph.hpp"

namespace {

using sph::Field;
using sph::Particles;
using Mat = std::array<std::array<double, 3>, 3>;

constexpr double tol = 1e-11;  // times |A|_max, see the header

double max_abs(const Mat& A) {
  double m = 0;
  for (const auto& row : A)
    for (double a : row) m = std::max(m, std::abs(a));
  return m;
}

// An n^3 cubic lattice of spacing 1 centred on the origin (coordinates are half-integers or
// integers: exact, so that the lattice is exactly symmetric in floating point), equal masses,
// v = A x, and h from compute_density (eta 1.487: ~100 neighbours, H ~ 2.9 spacings).
struct Lattice {
  Particles p;
  sph::scene::HydroConfig hydro;
  double half = 0;  // the lattice's half-width
};

Lattice lattice(int n, const Mat& A) {
  Lattice L;
  L.p = Particles(static_cast<std::size_t>(n * n * n));
  sph::test::require_hydro_fields(L.p);
  auto x = L.p.vec(Field::position);
  auto v = L.p.vec(Field::velocity);
  L.half = 0.5 * (n - 1);
  std::size_t i = 0;
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b)
      for (int c = 0; c < n; ++c, ++i) {
        const double r[3] = {a - L.half, b - L.half, c - L.half};
        for (int k = 0; k < 3; ++k) x[k][i] = r[k];
        for (int k = 0; k < 3; ++k) v[k][i] = A[k][0] * r[0] + A[k][1] * r[1] + A[k][2] * r[2];
        L.p.real(Field::mass)[i] = 1.0;
        L.p.real(Field::smoothing_length)[i] = L.hydro.eta;  // rho = 1: h = eta at convergence
        L.p.real(Field::internal_energy)[i] = 1.0;
      }
  sph::tree::NeighbourSearch ns;
  sph::physics::compute_density(L.p, ns, L.hydro, 3);
  return L;
}

// Lattice particles whose support lies inside the lattice (fact 2 of the header).
bool interior(const Lattice& L, std::size_t i) {
  const auto x = std::as_const(L.p).vec(Field::position);
  const double H = sph::test::OwnWendlandC2::gamma() * L.p.real(Field::smoothing_length)[i];
  for (int k = 0; k < 3; ++k)
    if (std::abs(x[k][i]) + H > L.half) return false;  // the whole support inside
  return true;
}

TEST(VelocityGradients, LinearFieldOnLatticeInteriorIsExact) {
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 3; ++trial) {
    Mat A;
    for (auto& row : A)
      for (double& a : row) a = u(rng);
    const Lattice L = lattice(12, A);
    const double tr = A[0][0] + A[1][1] + A[2][2];
    const double wx = A[2][1] - A[1][2], wy = A[0][2] - A[2][0], wz = A[1][0] - A[0][1];
    const double curl = std::sqrt(wx * wx + wy * wy + wz * wz);
    const auto dv = std::as_const(L.p).real(Field::velocity_divergence);
    const auto cv = std::as_const(L.p).real(Field::velocity_curl);
    const auto om = std::as_const(L.p).real(Field::grad_h);
    std::size_t inside = 0;
    double om_dev = 0, worst = 0;  // worst error / |A|_max
    for (std::size_t i = 0; i < L.p.size(); ++i) {
      if (!interior(L, i)) continue;
      ++inside;
      om_dev = std::max(om_dev, std::abs(om[i] - 1));
      worst =
          std::max({worst, std::abs(dv[i] - tr) / max_abs(A), std::abs(cv[i] - curl) / max_abs(A)});
    }
    std::cout << inside << " interior particles, worst error / |A| " << worst
              << ", |Omega - 1| up to " << om_dev << "\n";
    EXPECT_LE(worst, tol);
    EXPECT_GE(inside, 125u);  // 12^3 lattice, H ~ 2.9: a 5^3 or 6^3 core
    // Omega is not 1 here (by far more than tol), so a normalisation without it would fail.
    EXPECT_GT(om_dev, 1e-6);
  }
}

TEST(VelocityGradients, IsotropicExpansionIsExactEverywhere) {
  // Random open ball (surface and density gradient included): fact 1 of the header.
  const double a = -0.7;  // compression
  std::mt19937_64 rng(32);
  std::uniform_real_distribution<double> u(0.0, 1.0), s(-1.0, 1.0);
  const std::size_t n = 400;
  Particles p(n);
  sph::test::require_hydro_fields(p);
  auto x = p.vec(Field::position);
  auto v = p.vec(Field::velocity);
  for (std::size_t i = 0; i < n; ++i) {
    double d[3], r2 = 2;
    while (r2 > 1) {
      for (double& c : d) c = s(rng);
      r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    }
    for (int k = 0; k < 3; ++k) {
      x[k][i] = d[k] * (0.5 + 0.5 * u(rng));  // denser towards the centre
      v[k][i] = a * x[k][i];
    }
    p.real(Field::mass)[i] = (0.5 + u(rng)) / n;
    p.real(Field::smoothing_length)[i] = 0.2;
    p.real(Field::internal_energy)[i] = 1.0;
  }
  sph::scene::HydroConfig hydro;
  sph::tree::NeighbourSearch ns;
  sph::physics::compute_density(p, ns, hydro, 3);
  const auto dv = std::as_const(p).real(Field::velocity_divergence);
  const auto cv = std::as_const(p).real(Field::velocity_curl);
  const auto om = std::as_const(p).real(Field::grad_h);
  double worst = 0, om_lo = 1e300, om_hi = 0;  // worst error / |a|
  for (std::size_t i = 0; i < n; ++i) {
    om_lo = std::min(om_lo, om[i]);
    om_hi = std::max(om_hi, om[i]);
    worst = std::max({worst, std::abs(dv[i] - 3 * a) / std::abs(a), std::abs(cv[i]) / std::abs(a)});
  }
  std::cout << "worst error / |a| " << worst << ", Omega " << om_lo << ".." << om_hi << "\n";
  EXPECT_LE(worst, tol);
  EXPECT_GT(om_hi - om_lo, 0.02);  // Omega varies: the identity is not trivial here
  EXPECT_GT(om_lo, 0.2);           // and no particle sits at the library's Omega bound
}

// The Balsara switch on the loop's own estimates: off in a pure shear flow, on in a pure
// compression (Balsara 1995).
TEST(VelocityGradients, BalsaraOffInShearOnInCompression) {
  const double s = 0.5;
  const double c = 1.0;  // sound speed; with h ~ 1.5 the floor 1e-4 c/h ~ 7e-5 s
  for (const bool shear : {true, false}) {
    Mat A{};
    if (shear)
      A[0][1] = s;  // v = (s y, 0, 0)
    else
      A[0][0] = A[1][1] = A[2][2] = -s;  // v = -s x
    const Lattice L = lattice(12, A);
    const auto dv = std::as_const(L.p).real(Field::velocity_divergence);
    const auto cv = std::as_const(L.p).real(Field::velocity_curl);
    const auto h = std::as_const(L.p).real(Field::smoothing_length);
    std::size_t inside = 0;
    for (std::size_t i = 0; i < L.p.size(); ++i) {
      if (!interior(L, i)) continue;
      ++inside;
      const double f = sph::physics::balsara_factor(dv[i], cv[i], c, h[i]);
      if (shear) {
        // |div v| <= tol s (round-off), |curl v| = s: f <= tol.
        EXPECT_LE(f, tol) << "particle " << i;
      } else {
        // curl v <= tol s, |div v| = 3 s: f >= 1 - (tol s + 1e-4 c/h) / (3 s).
        EXPECT_GE(f, 1 - (tol * s + 1e-4 * c / h[i]) / (3 * s)) << "particle " << i;
      }
    }
    EXPECT_GE(inside, 125u);
  }
}

}  // namespace
