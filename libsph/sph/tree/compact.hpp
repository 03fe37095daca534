#pragma once
// Stream compaction for the pair loops: the positions k (ascending) of the values that pass a
// test, out of a group's candidate list. The physics computes r^2 to every candidate in a
// vectorised loop, then keeps the few within the support (typically 10-30%) so that its
// expensive pair terms run over a short, dense list. A scalar compaction costs a few cycles
// per candidate and dominates once the pair terms vectorise; with AVX-512 the mask of 16
// comparisons compresses the indices in a register (vpcompressd, register form: the memory
// form is microcoded on AMD Zen 4) and one store writes them.
#include <cstddef>
#include <cstdint>

#if defined(__AVX512F__)
#include <immintrin.h>
#endif

namespace sph::tree {

/// Slack that `out` needs beyond n entries (the vector path stores 16 at a time).
inline constexpr std::size_t compact_slack = 16;

/// Writes to out[0..m) the k in [0, n) with lo < v[k] < hi, ascending; returns m. `out`
/// must hold n + compact_slack entries.
inline std::size_t compact_between(const double* v, std::size_t n, double lo, double hi,
                                   std::uint32_t* out) {
  std::size_t m = 0, k = 0;
#if defined(__AVX512F__)
  const __m512d vlo = _mm512_set1_pd(lo), vhi = _mm512_set1_pd(hi);
  const __m512i step = _mm512_set1_epi32(16);
  __m512i idx = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
  for (; k + 16 <= n; k += 16) {
    const __m512d a = _mm512_loadu_pd(v + k), b = _mm512_loadu_pd(v + k + 8);
    const __mmask8 ma =
        _mm512_cmp_pd_mask(a, vhi, _CMP_LT_OQ) & _mm512_cmp_pd_mask(vlo, a, _CMP_LT_OQ);
    const __mmask8 mb =
        _mm512_cmp_pd_mask(b, vhi, _CMP_LT_OQ) & _mm512_cmp_pd_mask(vlo, b, _CMP_LT_OQ);
    const auto mask = static_cast<__mmask16>(ma | (static_cast<unsigned>(mb) << 8));
    _mm512_storeu_si512(out + m, _mm512_maskz_compress_epi32(mask, idx));
    m += static_cast<std::size_t>(__builtin_popcount(mask));
    idx = _mm512_add_epi32(idx, step);
  }
#endif
  for (; k < n; ++k) {
    out[m] = static_cast<std::uint32_t>(k);
    m += (lo < v[k] && v[k] < hi) ? 1u : 0u;
  }
  return m;
}

}  // namespace sph::tree
