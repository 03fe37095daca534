#pragma once
// Cartesian Taylor expansions of the Newtonian potential to total order P, the algebra of the
// fast multipole method (Dehnen 2000, ApJ 536, L39; Dehnen 2002, J. Comput. Phys. 179, 27).
//
// Multi-indices n = (n_x, n_y, n_z) with |n| <= P, ordered by degree; x^n = x^n_x y^n_y z^n_z,
// C(n, k) = prod_c binomial(n_c, k_c). With g(r) = 1/|r| and its Taylor coefficients
// a_n(r) = d^n g(r) / n!, so that g(r + s) = sum_n a_n(r) s^n:
//   multipole of a cell about its centre z_B:  M_n = sum_j m_j (x_j - z_B)^n
//   local expansion about z_A (Phi without -G): Phi(z_A + s) = sum_k L_k s^k,
//   M2L:  L_k += sum_{|n|+|k|<=P} (-1)^|n| C(n+k, k) a_{n+k}(z_A - z_B) M_n
//   M2M:  M_n(parent) += sum_{k<=n} C(n, k) d^(n-k) M_k(child),  d = z_child - z_parent
//   L2L:  L_m(child) += sum_{k>=m} C(k, m) t^(k-m) L_k(parent),  t = z_child - z_parent
//   L2P:  Phi = sum_k L_k s^k,  grad_c Phi = sum_k k_c L_k s^(k - e_c)
// The coefficients a_n follow from the recurrence (Laplace's equation for 1/r)
//   |n| r^2 a_n = -(2|n| - 1) sum_c r_c a_(n - e_c) - (|n| - 1) sum_c a_(n - 2 e_c),
// a_0 = 1/r (terms with a negative index are absent). Because a_n(-r) = (-1)^|n| a_n(r)
// exactly (the recurrence is odd in r term by term), the field a cell pair exchanges is the
// same truncated interaction seen from both sides: the cell-cell forces are antisymmetric and
// momentum is conserved to round-off (Dehnen 2000, sec. 2.2). Centres are the centres of mass,
// so the dipole vanishes and M2L skips it.
//
// The index tables are built at compile time and every operation is unrolled over them (fold
// expressions), so that each term is a fused multiply-add on fixed slots: a table-driven loop
// with gathers was 5-10x slower.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <utility>

namespace sph::gravity::expansion {

/// Number of multi-indices of total degree <= P.
constexpr int size_of(int P) {
  return (P + 1) * (P + 2) * (P + 3) / 6;
}

template <int P>
using Coefficients = std::array<double, size_of(P)>;

namespace detail {

struct Term {
  int out, in, with;  ///< out += coef * in * with (an a_n or a power, by operation)
  double coef;
};
struct Grad {
  int k, axis, lower;  ///< grad_axis Phi += factor L_k s^lower
  double factor;
};

constexpr double binomial(int top, int bottom) {
  double r = 1;
  for (int j = 1; j <= bottom; ++j) r = r * (top - bottom + j) / j;
  return r;
}

template <int P>
struct Indices {
  static constexpr int N = size_of(P);
  std::array<std::array<int, 3>, N> n{};
  std::array<int, N> degree{};
  constexpr Indices() {
    int i = 0;
    for (int d = 0; d <= P; ++d)
      for (int a = d; a >= 0; --a)
        for (int b = d - a; b >= 0; --b) {
          n[i] = {a, b, d - a - b};
          degree[i++] = d;
        }
  }
  constexpr int index(int a, int b, int c) const {
    if (a < 0 || b < 0 || c < 0) return -1;
    for (int i = 0; i < N; ++i)
      if (n[i][0] == a && n[i][1] == b && n[i][2] == c) return i;
    return -1;
  }
};

template <int P>
inline constexpr Indices<P> indices{};

template <int P>
constexpr int m2l_count() {
  const auto& I = indices<P>;
  int c = 0;
  for (int k = 0; k < I.N; ++k)
    for (int m = 0; m < I.N; ++m)
      if (I.degree[k] + I.degree[m] <= P && I.degree[m] != 1) ++c;
  return c;
}

template <int P>
constexpr std::array<Term, m2l_count<P>()> m2l_terms() {
  const auto& I = indices<P>;
  std::array<Term, m2l_count<P>()> t{};
  int e = 0;
  for (int k = 0; k < I.N; ++k)
    for (int m = 0; m < I.N; ++m) {
      if (I.degree[k] + I.degree[m] > P || I.degree[m] == 1) continue;
      double c = I.degree[m] % 2 ? -1.0 : 1.0;
      for (int a = 0; a < 3; ++a) c *= binomial(I.n[k][a] + I.n[m][a], I.n[k][a]);
      t[e++] = {k, m, I.index(I.n[k][0] + I.n[m][0], I.n[k][1] + I.n[m][1], I.n[k][2] + I.n[m][2]),
                c};
    }
  return t;
}

template <int P>
constexpr int shift_count() {
  const auto& I = indices<P>;
  int c = 0;
  for (int hi = 0; hi < I.N; ++hi)
    for (int lo = 0; lo < I.N; ++lo)
      if (I.n[lo][0] <= I.n[hi][0] && I.n[lo][1] <= I.n[hi][1] && I.n[lo][2] <= I.n[hi][2]) ++c;
  return c;
}

// out = lo, in = hi (lo <= hi componentwise), with = hi - lo, coef = C(hi, lo).
template <int P>
constexpr std::array<Term, shift_count<P>()> shift_terms() {
  const auto& I = indices<P>;
  std::array<Term, shift_count<P>()> t{};
  int e = 0;
  for (int hi = 0; hi < I.N; ++hi)
    for (int lo = 0; lo < I.N; ++lo) {
      if (I.n[lo][0] > I.n[hi][0] || I.n[lo][1] > I.n[hi][1] || I.n[lo][2] > I.n[hi][2]) continue;
      double c = 1;
      for (int a = 0; a < 3; ++a) c *= binomial(I.n[hi][a], I.n[lo][a]);
      t[e++] = {lo, hi,
                I.index(I.n[hi][0] - I.n[lo][0], I.n[hi][1] - I.n[lo][1], I.n[hi][2] - I.n[lo][2]),
                c};
    }
  return t;
}

template <int P>
constexpr int gradient_count() {
  const auto& I = indices<P>;
  int c = 0;
  for (int k = 0; k < I.N; ++k)
    for (int a = 0; a < 3; ++a) c += I.n[k][a] > 0;
  return c;
}

template <int P>
constexpr std::array<Grad, gradient_count<P>()> gradient_terms() {
  const auto& I = indices<P>;
  std::array<Grad, gradient_count<P>()> t{};
  int e = 0;
  for (int k = 0; k < I.N; ++k)
    for (int a = 0; a < 3; ++a)
      if (I.n[k][a] > 0) {
        auto m = I.n[k];
        m[a] -= 1;
        t[e++] = {k, a, I.index(m[0], m[1], m[2]), static_cast<double>(I.n[k][a])};
      }
  return t;
}

// The recurrence's neighbours of index k: n - e_c and n - 2 e_c (or -1); and for the powers,
// the first axis c with n_c > 0 and the index of n - e_c.
template <int P>
struct Recurrence {
  std::array<std::array<int, 3>, size_of(P)> minus1{}, minus2{};
  std::array<int, size_of(P)> from{}, axis{};
  constexpr Recurrence() {
    const auto& I = indices<P>;
    for (int k = 0; k < I.N; ++k) {
      from[k] = -1;
      for (int c = 0; c < 3; ++c) {
        auto m = I.n[k];
        m[c] -= 1;
        minus1[k][c] = I.index(m[0], m[1], m[2]);
        m[c] -= 1;
        minus2[k][c] = I.index(m[0], m[1], m[2]);
        if (from[k] < 0 && minus1[k][c] >= 0) from[k] = minus1[k][c], axis[k] = c;
      }
    }
  }
};

template <int P>
inline constexpr auto m2l_table = m2l_terms<P>();
template <int P>
inline constexpr auto shift_table = shift_terms<P>();
template <int P>
inline constexpr auto gradient_table = gradient_terms<P>();
template <int P>
inline constexpr Recurrence<P> recurrence{};

template <std::size_t Offset, class F, std::size_t... E>
inline void unrolled_part(F& f, std::index_sequence<E...>) {
  (f(std::integral_constant<std::size_t, Offset + E>{}), ...);
}

// f(0), ..., f(Count - 1) with constant arguments, in order. In folds of at most 128 terms:
// clang caps a fold expression's nesting at 256.
template <std::size_t Count, class F>
inline void unrolled(F&& f) {
  constexpr std::size_t chunk = 128;
  [&]<std::size_t... C>(std::index_sequence<C...>) {
    (unrolled_part<C * chunk>(f, std::make_index_sequence<std::min(chunk, Count - C * chunk)>{}),
     ...);
  }
  (std::make_index_sequence<(Count + chunk - 1) / chunk>{});
}

}  // namespace detail

/// Index of the multi-index (a, b, c) in the coefficient arrays of order P (-1 if absent).
template <int P>
constexpr int index_of(int a, int b, int c) {
  return detail::indices<P>.index(a, b, c);
}

/// s^n for every multi-index of order P.
template <int P>
inline void powers(double sx, double sy, double sz, Coefficients<P>& out) {
  const double s[3] = {sx, sy, sz};
  out[0] = 1.0;
  detail::unrolled<size_of(P) - 1>([&](auto e) {
    constexpr int k = static_cast<int>(e) + 1;
    out[k] = out[detail::recurrence<P>.from[k]] * s[detail::recurrence<P>.axis[k]];
  });
}

/// Taylor coefficients a_n(r) of 1/|r| (see above).
template <int P>
inline void inverse_distance_coefficients(double rx, double ry, double rz, Coefficients<P>& a) {
  const double ir2 = 1.0 / (rx * rx + ry * ry + rz * rz);
  const double r[3] = {rx, ry, rz};
  a[0] = std::sqrt(ir2);
  detail::unrolled<size_of(P) - 1>([&](auto e) {
    constexpr int k = static_cast<int>(e) + 1;
    constexpr auto& rec = detail::recurrence<P>;
    constexpr int m = detail::indices<P>.degree[k];
    double s1 = 0, s2 = 0;
    detail::unrolled<3>([&](auto cc) {
      constexpr int c = static_cast<int>(cc);
      if constexpr (rec.minus1[k][c] >= 0) s1 += r[c] * a[rec.minus1[k][c]];
      if constexpr (rec.minus2[k][c] >= 0) s2 += a[rec.minus2[k][c]];
    });
    constexpr double c1 = (2.0 * m - 1.0) / m, c2 = (m - 1.0) / m;
    a[k] = -(c1 * s1 + c2 * s2) * ir2;
  });
}

/// M2L: L += the local expansion of multipole M seen at offset r = z_sink - z_source, from
/// a = inverse_distance_coefficients(r).
template <int P>
inline void multipole_to_local(const Coefficients<P>& M, const Coefficients<P>& a,
                               Coefficients<P>& L) {
  detail::unrolled<detail::m2l_table<P>.size()>([&](auto e) {
    constexpr detail::Term t = detail::m2l_table<P>[e];
    L[t.out] += t.coef * M[t.in] * a[t.with];
  });
}

/// M2L for a batch of W source cells at once, one per SIMD lane, summed into L: r the offsets
/// z_sink - z_source, M[n][w] the sources' moments by lane. Unused lanes carry zero moments
/// and r = (1, 0, 0). The lanes are added into L in lane order after the batch, so the sum
/// depends only on the list and its batching, never on the thread that runs it.
template <int P, int W>
inline void multipole_to_local_batch(const double (&rx)[W], const double (&ry)[W],
                                     const double (&rz)[W], const double (&M)[size_of(P)][W],
                                     Coefficients<P>& L) {
  constexpr int N = size_of(P);
  alignas(64) double a[N][W];
  alignas(64) double ir2[W];
#pragma omp simd
  for (int w = 0; w < W; ++w) {
    ir2[w] = 1.0 / (rx[w] * rx[w] + ry[w] * ry[w] + rz[w] * rz[w]);
    a[0][w] = std::sqrt(ir2[w]);
  }
  const double* r[3] = {rx, ry, rz};
  detail::unrolled<N - 1>([&](auto e) {
    constexpr int k = static_cast<int>(e) + 1;
    constexpr auto& rec = detail::recurrence<P>;
    constexpr int m = detail::indices<P>.degree[k];
    constexpr double c1 = (2.0 * m - 1.0) / m, c2 = (m - 1.0) / m;
    alignas(64) double s1[W] = {}, s2[W] = {};
    detail::unrolled<3>([&](auto cc) {
      constexpr int c = static_cast<int>(cc);
      if constexpr (rec.minus1[k][c] >= 0) {
#pragma omp simd
        for (int w = 0; w < W; ++w) s1[w] += r[c][w] * a[rec.minus1[k][c]][w];
      }
      if constexpr (rec.minus2[k][c] >= 0) {
#pragma omp simd
        for (int w = 0; w < W; ++w) s2[w] += a[rec.minus2[k][c]][w];
      }
    });
#pragma omp simd
    for (int w = 0; w < W; ++w) a[k][w] = -(c1 * s1[w] + c2 * s2[w]) * ir2[w];
  });
  alignas(64) double acc[N][W] = {};
  detail::unrolled<detail::m2l_table<P>.size()>([&](auto e) {
    constexpr detail::Term t = detail::m2l_table<P>[e];
#pragma omp simd
    for (int w = 0; w < W; ++w) acc[t.out][w] += t.coef * M[t.in][w] * a[t.with][w];
  });
  for (int k = 0; k < N; ++k) {
    double sum = L[k];
    for (int w = 0; w < W; ++w) sum += acc[k][w];
    L[k] = sum;
  }
}

/// M2M: parent += the child's multipole moved by d = z_child - z_parent (dp = powers(d)).
template <int P>
inline void shift_multipole(const Coefficients<P>& child, const Coefficients<P>& dp,
                            Coefficients<P>& parent) {
  detail::unrolled<detail::shift_table<P>.size()>([&](auto e) {
    constexpr detail::Term t = detail::shift_table<P>[e];
    parent[t.in] += t.coef * dp[t.with] * child[t.out];
  });
}

/// L2L: child += the parent's local expansion re-centred by t = z_child - z_parent
/// (tp = powers(t)).
template <int P>
inline void shift_local(const Coefficients<P>& parent, const Coefficients<P>& tp,
                        Coefficients<P>& child) {
  detail::unrolled<detail::shift_table<P>.size()>([&](auto e) {
    constexpr detail::Term t = detail::shift_table<P>[e];
    child[t.out] += t.coef * tp[t.with] * parent[t.in];
  });
}

/// L2P: the expansion's value and gradient at offset s (sp = powers(s)).
template <int P>
inline void evaluate_local(const Coefficients<P>& L, const Coefficients<P>& sp, double& value,
                           double (&gradient)[3]) {
  double v = 0;
  detail::unrolled<size_of(P)>([&](auto e) { v += L[e] * sp[e]; });
  double g[3] = {0, 0, 0};
  detail::unrolled<detail::gradient_table<P>.size()>([&](auto e) {
    constexpr detail::Grad t = detail::gradient_table<P>[e];
    g[t.axis] += t.factor * L[t.k] * sp[t.lower];
  });
  value = v;
  gradient[0] = g[0], gradient[1] = g[1], gradient[2] = g[2];
}

}  // namespace sph::gravity::expansion
