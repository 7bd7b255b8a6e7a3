// SPDX-License-Identifier: MIT
// Sorting one neighbour list (distinct indices, a few dozen of them): the other inner loop of
// every backend, after the distance test.
//
// Two implementations of one contract, tested against std::sort (tests/neighbors):
//   - sort_small_scalar: a branch-free rank sort. Each entry's place is the number of entries
//     smaller than it, an O(k²) count that compiles to vector compares.
//   - sort_small_simd (AVX-512F builds): a bitonic sorting network in registers, 16 indices per
//     register, for up to 128 indices (8 registers). A list is loaded with masked loads, padded
//     with the largest index, sorted, and stored back with masked stores: ~10 compare-exchange
//     steps of 3 instructions per register for 16 entries, ~15 for 32, ~21 for 64.
// Both avoid mispredicted branches, which made insertion sort most of a cell-list query's time.
// Lists longer than either handles use std::sort.
#pragma once

#include "neighbors/distance_kernels.hpp"  // SOFTLAB_HAVE_AVX512

#include <algorithm>
#include <cstddef>

namespace softlab::neighbors {

inline constexpr std::ptrdiff_t kRankSortMax = 64;

inline void sort_small_scalar(Index* first, Index* last) {
  const std::ptrdiff_t k = last - first;
  if (k < 2) return;
  if (k > kRankSortMax) {
    std::sort(first, last);
    return;
  }
  Index copy[kRankSortMax];
  std::copy(first, last, copy);
  for (std::ptrdiff_t i = 0; i < k; ++i) {
    const Index v = copy[i];
    Index rank = 0;
    for (std::ptrdiff_t j = 0; j < k; ++j) rank += copy[j] < v;
    first[rank] = v;
  }
}

#if SOFTLAB_HAVE_AVX512
// GCC 12's _mm512_undefined_epi32 (inside permutexvar and min/max) trips -Wuninitialized once
// inlined (GCC bug 105593, fixed in GCC 13).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#endif
namespace bitonic {

// The network's steps are forced inline: left to the inliner, whether sort16 and sort_registers
// were inlined into sort_small_simd changed with unrelated edits elsewhere in the translation
// unit, and the calls cost 4 % of a random-order `grid` query (20,000 points, 1 thread).
#define SOFTLAB_BITONIC_STEP [[gnu::always_inline]] inline

// Lane i's partner is lane i ^ Xor; lanes whose bit `Upper` is set keep the larger value.
template <int Xor, int Upper>
SOFTLAB_BITONIC_STEP __m512i exchange(__m512i x) {
  const __m512i lane = _mm512_set_epi32(15, 14, 13, 12, 11, 10, 9, 8, 7, 6, 5, 4, 3, 2, 1, 0);
  const __m512i partner = _mm512_xor_si512(lane, _mm512_set1_epi32(Xor));
  constexpr __mmask16 upper = [] {
    unsigned m = 0;
    for (int i = 0; i < 16; ++i) m |= (i & Upper) ? 1u << i : 0u;
    return static_cast<__mmask16>(m);
  }();
  const __m512i y = _mm512_permutexvar_epi32(partner, x);
  return _mm512_mask_max_epu32(_mm512_min_epu32(x, y), upper, x, y);
}

SOFTLAB_BITONIC_STEP __m512i reverse(__m512i x) {
  return _mm512_permutexvar_epi32(_mm512_set_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15), x);
}

// Sorts the 16 lanes ascending: merges of 2, 4, 8, 16 (each a flip, then half-cleaners).
SOFTLAB_BITONIC_STEP __m512i sort16(__m512i x) {
  x = exchange<1, 1>(x);
  x = exchange<3, 2>(x);
  x = exchange<1, 1>(x);
  x = exchange<7, 4>(x);
  x = exchange<2, 2>(x);
  x = exchange<1, 1>(x);
  x = exchange<15, 8>(x);
  x = exchange<4, 4>(x);
  x = exchange<2, 2>(x);
  return exchange<1, 1>(x);
}

// Sorts a bitonic-split register (every lane pair at distance 8, 4, 2, 1 still to clean).
SOFTLAB_BITONIC_STEP __m512i clean16(__m512i x) {
  x = exchange<8, 8>(x);
  x = exchange<4, 4>(x);
  x = exchange<2, 2>(x);
  return exchange<1, 1>(x);
}

// Sorts R registers as one sequence of 16·R values (R = 1, 2, 4, 8): each register sorted, then
// merges of 32, 64, … values. A merge of a block of B registers flips (value i against value
// S − 1 − i: register j against the reversed register B − 1 − j), then half-cleans across
// registers at distances B/4 … 1 and within each register.
template <int R>
SOFTLAB_BITONIC_STEP void sort_registers(__m512i* v) {
  for (int j = 0; j < R; ++j) v[j] = sort16(v[j]);
  for (int block = 2; block <= R; block *= 2) {
    for (int b0 = 0; b0 < R; b0 += block) {
      for (int j = 0; j < block / 2; ++j) {
        const __m512i lo = v[b0 + j], hi = reverse(v[b0 + block - 1 - j]);
        v[b0 + j] = _mm512_min_epu32(lo, hi);
        v[b0 + block - 1 - j] = reverse(_mm512_max_epu32(lo, hi));
      }
      for (int d = block / 4; d >= 1; d /= 2)
        for (int j = b0; j < b0 + block; ++j)
          if ((j - b0) % (2 * d) < d) {
            const __m512i a = v[j], b = v[j + d];
            v[j] = _mm512_min_epu32(a, b);
            v[j + d] = _mm512_max_epu32(a, b);
          }
    }
    for (int j = 0; j < R; ++j) v[j] = clean16(v[j]);
  }
}

// Loads k ≤ 16·R values from `in` (padding with the largest index), sorts, stores k to `out`
// (which may be `in`).
template <int R>
inline void sort_n(const Index* in, std::ptrdiff_t k, Index* out) {
  __m512i v[R];
  const __m512i pad = _mm512_set1_epi32(-1);
  for (int j = 0; j < R; ++j) {
    const std::ptrdiff_t left = std::clamp<std::ptrdiff_t>(k - 16 * j, 0, 16);
    const __mmask16 m = static_cast<__mmask16>((1u << left) - 1);
    v[j] = _mm512_mask_loadu_epi32(pad, m, in + 16 * j);
  }
  sort_registers<R>(v);
  for (int j = 0; j < R; ++j) {
    const std::ptrdiff_t left = std::clamp<std::ptrdiff_t>(k - 16 * j, 0, 16);
    _mm512_mask_storeu_epi32(out + 16 * j, static_cast<__mmask16>((1u << left) - 1), v[j]);
  }
}

#undef SOFTLAB_BITONIC_STEP
}  // namespace bitonic

// Sorts [in, in + k) ascending into [out, out + k); `out` may equal `in`, or not overlap it.
inline void sort_small_simd(const Index* in, std::ptrdiff_t k, Index* out) {
  if (k < 2) {  // nothing to sort (contact lists are mostly this short): no register round trip
    if (k == 1) out[0] = in[0];
    return;
  }
  if (k <= 16) return bitonic::sort_n<1>(in, k, out);
  if (k <= 32) return bitonic::sort_n<2>(in, k, out);
  if (k <= 64) return bitonic::sort_n<4>(in, k, out);
  if (k <= 128) return bitonic::sort_n<8>(in, k, out);
  if (out != in) std::copy(in, in + k, out);
  std::sort(out, out + k);
}
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
#endif

// Sorts [in, in + k) ascending into [out, out + k) with the fastest kernel of this build; `out`
// may equal `in`, or not overlap it.
inline void sort_small_into(const Index* in, std::ptrdiff_t k, Index* out) {
#if SOFTLAB_HAVE_AVX512
  sort_small_simd(in, k, out);
#else
  if (out != in) std::copy(in, in + k, out);
  sort_small_scalar(out, out + k);
#endif
}

// Sorts one neighbour list in place.
inline void sort_list(Index* first, Index* last) { sort_small_into(first, last - first, first); }

}  // namespace softlab::neighbors
