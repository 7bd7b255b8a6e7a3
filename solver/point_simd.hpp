// AVX-512 (F + VL) access to points stored as three doubles each (x0 y0 z0 x1 ..., the layout of
// a span of Vec3d): one point in the low three lanes of a 256-bit vector, the fourth lane zero.
// Nothing past a point's three coordinates is read or written (but by load3_padded), so the last
// point of an array is loaded and stored like any other. The kernels that use it keep a scalar
// twin for other builds; each lane does the operations of the scalar code, in its order, so both
// give the same bits (the portable build's reference hashes are those of the native one:
// ctest --preset counts).
#pragma once

#if defined(__AVX512F__) && defined(__AVX512VL__)
#include <immintrin.h>
#define SOFTLAB_POINT_AVX512 1
#else
#define SOFTLAB_POINT_AVX512 0
#endif

namespace softlab::point_simd {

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
// A 128-bit and a 64-bit load, and three stores: on this AMD Zen 4 host, masked 256-bit loads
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
#endif

}  // namespace softlab::point_simd
