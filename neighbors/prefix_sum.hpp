// SPDX-License-Identifier: MIT
// The counting sort's prefix sum (CellList::build): each cell's count replaced by the number of
// points in the cells before it. A body's grid is mostly empty cells (40,962 points on a sphere:
// 12,370 of 185,193 occupied), and a scalar pass over every cell took about 80 µs per build
// there, more than counting and placing the points (about 55).
//
// Two implementations of one contract, tested against each other and std::exclusive_scan
// (tests/neighbors):
//   - exclusive_prefix_sum_scalar: one add per cell, carried from cell to cell.
//   - exclusive_prefix_sum_simd (AVX-512F builds): 16 cells per register, a log-step scan of
//     4 shifted adds, and one store for a run of 16 empty cells. 185,193 cells: 13 against 71 µs
//     in cache (0.1 against 0.4 ns per cell).
// Both return how many counts were not zero (the occupied cells).
#pragma once

#include "neighbors/distance_kernels.hpp"  // SOFTLAB_HAVE_AVX512

#include <bit>
#include <cstddef>

namespace softlab::neighbors {

inline std::size_t exclusive_prefix_sum_scalar(Index* counts, std::size_t m, Index next = 0) {
  std::size_t nonzero = 0;
  for (std::size_t c = 0; c < m; ++c) {
    const Index count = counts[c];
    counts[c] = next;
    next += count;
    nonzero += count != 0;
  }
  return nonzero;
}

#if SOFTLAB_HAVE_AVX512
// GCC 12's _mm512_undefined_epi32 (inside permutexvar) trips -Wuninitialized once inlined
// (GCC bug 105593, fixed in GCC 13), as in sort_kernels.hpp.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#endif
inline std::size_t exclusive_prefix_sum_simd(Index* counts, std::size_t m) {
  const __m512i zero = _mm512_setzero_si512();
  const __m512i last_lane = _mm512_set1_epi32(15);
  __m512i before = zero;  // the sum of every count so far, in each lane
  std::size_t nonzero = 0, c = 0;
  for (; c + 16 <= m; c += 16) {
    const __m512i x = _mm512_loadu_si512(counts + c);
    const __mmask16 occupied = _mm512_test_epi32_mask(x, x);
    if (occupied == 0) {
      _mm512_storeu_si512(counts + c, before);
      continue;
    }
    nonzero += static_cast<std::size_t>(std::popcount(static_cast<unsigned>(occupied)));
    // Inclusive scan in the register: add the vector shifted up by 1, 2, 4 and 8 lanes.
    __m512i s = _mm512_add_epi32(x, _mm512_alignr_epi32(x, zero, 15));
    s = _mm512_add_epi32(s, _mm512_alignr_epi32(s, zero, 14));
    s = _mm512_add_epi32(s, _mm512_alignr_epi32(s, zero, 12));
    s = _mm512_add_epi32(s, _mm512_alignr_epi32(s, zero, 8));
    const __m512i through = _mm512_add_epi32(s, before);
    _mm512_storeu_si512(counts + c, _mm512_sub_epi32(through, x));
    before = _mm512_permutexvar_epi32(last_lane, through);
  }
  const auto next = static_cast<Index>(_mm_cvtsi128_si32(_mm512_castsi512_si128(before)));
  return nonzero + exclusive_prefix_sum_scalar(counts + c, m - c, next);
}
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
#endif

// counts[0 … m) → their exclusive prefix sums, with the fastest kernel of this build; returns
// how many counts were not zero.
inline std::size_t exclusive_prefix_sum(Index* counts, std::size_t m) {
#if SOFTLAB_HAVE_AVX512
  return exclusive_prefix_sum_simd(counts, m);
#else
  return exclusive_prefix_sum_scalar(counts, m);
#endif
}

}  // namespace softlab::neighbors
