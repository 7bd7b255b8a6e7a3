// SPDX-License-Identifier: MIT
// AVX-512 (F + VL) access to points stored as three doubles each (x0 y0 z0 x1 ..., the layout of
// a span of Vec3d): one point in the low three lanes of a 256-bit vector, the fourth lane zero,
// and eight points as one 512-bit vector per coordinate (transpose8x3, store8x3). Nothing past a
// point's three coordinates is written, and nothing past an array's end is read (load3_next reads
// the next point's first coordinate, so it is for any point but the last; load3_padded is for
// arrays with a spare point). The kernels that use it keep a scalar twin for other builds; each
// lane does the operations of the scalar code, in its order, so both give the same bits (the
// portable build's reference hashes are those of the native one: ctest --preset counts).
#pragma once

#if defined(__AVX512F__) && defined(__AVX512VL__)
#include <immintrin.h>
#define SOFTLAB_POINT_AVX512 1
#else
#define SOFTLAB_POINT_AVX512 0
#endif

namespace softlab::inline solver::point_simd {

// Whether the kernels take their AVX-512 paths where the build has them (the default), or the
// scalar twins: set only between steps, by the tests that compare the two and the benchmark rows
// that measure what the SIMD paths gain (kernels_scalar/).
inline bool& enabled_flag() {
  static bool on = true;
  return on;
}
[[nodiscard]] inline bool enabled() { return SOFTLAB_POINT_AVX512 && enabled_flag(); }
inline void set_enabled(bool on) { enabled_flag() = on; }

#if SOFTLAB_POINT_AVX512
// A 128-bit and a 64-bit load, and three stores: on this AMD Zen 5 host, masked 256-bit loads
// and stores made the kernels 1.3–1.6× slower than their scalar twins.
inline __m256d load3(const double* p) {
  return _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(p)), _mm_load_sd(p + 2), 1);
}
inline void store3(double* p, __m256d v) {
  const __m128d lo = _mm256_castpd256_pd128(v);
  _mm_storel_pd(p, lo);
  _mm_storeh_pd(p + 1, lo);
  _mm_storel_pd(p + 2, _mm256_extractf128_pd(v, 1));
}

// The same for any point but an array's last, in one 256-bit load: its fourth lane holds the next
// point's first coordinate, which a caller must leave unused (transpose8x3 drops it).
inline __m256d load3_next(const double* p) { return _mm256_loadu_pd(p); }

// Whether any of the N (16 or 24) 32-bit point indices from p is `last`: a block of kernel
// loads with none of them may load every point by load3_next.
template <int N>
inline bool any_is(const unsigned* p, unsigned last) {
  static_assert(N == 16 || N == 24);
  const __m512i l = _mm512_set1_epi32(static_cast<int>(last));
  __mmask16 hit = _mm512_cmpeq_epi32_mask(_mm512_loadu_si512(p), l);
  if constexpr (N == 24)
    hit |= _mm256_cmpeq_epi32_mask(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(p + 16)),
                                   _mm512_castsi512_si256(l));
  return hit != 0;
}

// The same from an array with a spare point after its last: one 256-bit load.
inline __m256d load3_padded(const double* p) { return _mm256_loadu_pd(p); }

// a × b of two points, lane by lane the expression Eigen's cross() evaluates:
// (a_y b_z − a_z b_y, a_z b_x − a_x b_z, a_x b_y − a_y b_x).
inline __m256d cross3(__m256d a, __m256d b) {
  const __m256d a_yzx = _mm256_permute4x64_pd(a, _MM_SHUFFLE(3, 0, 2, 1));
  const __m256d a_zxy = _mm256_permute4x64_pd(a, _MM_SHUFFLE(3, 1, 0, 2));
  const __m256d b_yzx = _mm256_permute4x64_pd(b, _MM_SHUFFLE(3, 0, 2, 1));
  const __m256d b_zxy = _mm256_permute4x64_pd(b, _MM_SHUFFLE(3, 1, 0, 2));
  return _mm256_sub_pd(_mm256_mul_pd(a_yzx, b_zxy), _mm256_mul_pd(a_zxy, b_yzx));
}

// Eight points (c0 c1 c2 _, as load3 gives them) into three vectors of 8: component 0, 1 and 2.
inline void transpose8x3(const __m256d (&r)[8], __m512d& c0, __m512d& c1, __m512d& c2) {
  const __m512d r01 = _mm512_insertf64x4(_mm512_castpd256_pd512(r[0]), r[1], 1);  // 0 1 2 _ | 0 1 2 _
  const __m512d r23 = _mm512_insertf64x4(_mm512_castpd256_pd512(r[2]), r[3], 1);
  const __m512d r45 = _mm512_insertf64x4(_mm512_castpd256_pd512(r[4]), r[5], 1);
  const __m512d r67 = _mm512_insertf64x4(_mm512_castpd256_pd512(r[6]), r[7], 1);
  // Per 128-bit lane: lo takes element 0 of each source, hi element 1.
  const __m512d lo0 = _mm512_unpacklo_pd(r01, r23);  // c0 of rows 0 2, c2 of 0 2, c0 of 1 3, c2 of 1 3
  const __m512d hi0 = _mm512_unpackhi_pd(r01, r23);  // c1 of rows 0 2, _, c1 of 1 3, _
  const __m512d lo1 = _mm512_unpacklo_pd(r45, r67);  // the same for rows 4 6 and 5 7
  const __m512d hi1 = _mm512_unpackhi_pd(r45, r67);
  const __m512i even = _mm512_setr_epi64(0, 4, 1, 5, 8, 12, 9, 13);  // rows 0..7 in order
  const __m512i odd = _mm512_setr_epi64(2, 6, 3, 7, 10, 14, 11, 15);
  c0 = _mm512_permutex2var_pd(lo0, even, lo1);
  c1 = _mm512_permutex2var_pd(hi0, even, hi1);
  c2 = _mm512_permutex2var_pd(lo0, odd, lo1);
}

// The inverse for eight consecutive points: components x, y, z of points 0..7 stored as
// x0 y0 z0 x1 ... z7, 24 doubles from p, in three full stores.
inline void store8x3(double* p, __m512d x, __m512d y, __m512d z) {
  // Each output vector takes two of the inputs by a two-source permute, then the third's
  // elements into the remaining lanes by a masked one-source permute.
  const __m512i xy0 = _mm512_setr_epi64(0, 8, 0, 1, 9, 0, 2, 10);    // x0 y0 _ x1 y1 _ x2 y2
  const __m512i z0 = _mm512_setr_epi64(0, 0, 0, 0, 0, 1, 0, 0);      // lanes 2, 5: z0 z1
  const __m512i yz1 = _mm512_setr_epi64(10, 0, 3, 11, 0, 4, 12, 0);  // z2 _ y3 z3 _ y4 z4 _ (z as 2nd)
  const __m512i x1 = _mm512_setr_epi64(0, 3, 0, 0, 4, 0, 0, 5);      // lanes 1, 4, 7: x3 x4 x5
  const __m512i xz2 = _mm512_setr_epi64(0, 13, 6, 0, 14, 7, 0, 15);  // _ z5 x6 _ z6 x7 _ z7 (z as 2nd)
  const __m512i y2 = _mm512_setr_epi64(5, 0, 0, 6, 0, 0, 7, 0);      // lanes 0, 3, 6: y5 y6 y7
  const __m512d o0 = _mm512_mask_permutexvar_pd(_mm512_permutex2var_pd(x, xy0, y), 0x24, z0, z);
  const __m512d o1 = _mm512_mask_permutexvar_pd(_mm512_permutex2var_pd(y, yz1, z), 0x92, x1, x);
  const __m512d o2 = _mm512_mask_permutexvar_pd(_mm512_permutex2var_pd(x, xz2, z), 0x49, y2, y);
  _mm512_storeu_pd(p, o0);
  _mm512_storeu_pd(p + 8, o1);
  _mm512_storeu_pd(p + 16, o2);
}
#endif

}  // namespace softlab::solver::point_simd
