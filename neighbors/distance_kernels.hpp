// SPDX-License-Identifier: MIT
// The inner loop of the cell-list backends: test a query point against a contiguous run of
// candidates (structure-of-arrays copies sorted by cell) and append the indices that pass.
//
// Two implementations of one contract, tested against each other (tests/neighbors): a
// branch-free scalar loop, and AVX-512 (F + VL) when the build targets it. Both compute
// d² = (dx·dx + dy·dy) + dz·dz with dx = q.x − x exactly as distance2() does (FMA contraction
// is off project-wide), so they agree bit for bit with every other backend.
//
// The view is taken by value: its pointers are then locals the stores through `out` cannot
// alias, and stay in registers.
//
// `out` must have room for (end − begin) + 16 indices: the SIMD path stores whole vectors.
#pragma once

#include "core/types.hpp"

#include <cstddef>

#if defined(__AVX512F__) && defined(__AVX512VL__)
#include <immintrin.h>
#define SOFTLAB_HAVE_AVX512 1
#else
#define SOFTLAB_HAVE_AVX512 0
#endif

namespace softlab::neighbors {

// Instruction set the SIMD kernel was built for, for benchmark context.
inline constexpr const char* kKernelIsa = SOFTLAB_HAVE_AVX512 ? "avx512" : "scalar";

template <class Real>
struct SoaView {
  const Real* x;
  const Real* y;
  const Real* z;
  const Index* id;
};

template <class Real>
inline Index* gather_scalar(SoaView<Real> s, std::size_t begin, std::size_t end, const Vec3<Real>& q, Real r2,
                            Index self, Index* out) {
  for (std::size_t j = begin; j < end; ++j) {
    const Real dx = q.x() - s.x[j], dy = q.y() - s.y[j], dz = q.z() - s.z[j];
    const Real d2 = dx * dx + dy * dy + dz * dz;
    *out = s.id[j];
    out += (d2 <= r2) & (s.id[j] != self);
  }
  return out;
}

#if SOFTLAB_HAVE_AVX512
inline Index* gather_simd(SoaView<float> s, std::size_t begin, std::size_t end, const Vec3<float>& q, float r2,
                          Index self, Index* out) {
  const __m512 qx = _mm512_set1_ps(q.x()), qy = _mm512_set1_ps(q.y()), qz = _mm512_set1_ps(q.z());
  const __m512 vr2 = _mm512_set1_ps(r2);
  const __m512i vself = _mm512_set1_epi32(static_cast<int>(self));
  for (std::size_t j = begin; j < end; j += 16) {
    const std::size_t left = end - j;
    const __mmask16 lanes = left >= 16 ? __mmask16(0xFFFF) : __mmask16((1u << left) - 1);
    const __m512 dx = _mm512_sub_ps(qx, _mm512_maskz_loadu_ps(lanes, s.x + j));
    const __m512 dy = _mm512_sub_ps(qy, _mm512_maskz_loadu_ps(lanes, s.y + j));
    const __m512 dz = _mm512_sub_ps(qz, _mm512_maskz_loadu_ps(lanes, s.z + j));
    const __m512 d2 = _mm512_add_ps(_mm512_add_ps(_mm512_mul_ps(dx, dx), _mm512_mul_ps(dy, dy)), _mm512_mul_ps(dz, dz));
    const __m512i ids = _mm512_maskz_loadu_epi32(lanes, s.id + j);
    const __mmask16 hit = _mm512_mask_cmp_ps_mask(lanes, d2, vr2, _CMP_LE_OQ) & _mm512_cmpneq_epi32_mask(ids, vself);
    // Compress in a register, then store the whole vector: compress-to-memory is slow on
    // some cores (microcoded on AMD Zen 4).
    _mm512_storeu_si512(out, _mm512_maskz_compress_epi32(hit, ids));
    out += __builtin_popcount(hit);
  }
  return out;
}

inline Index* gather_simd(SoaView<double> s, std::size_t begin, std::size_t end, const Vec3<double>& q, double r2,
                          Index self, Index* out) {
  const __m512d qx = _mm512_set1_pd(q.x()), qy = _mm512_set1_pd(q.y()), qz = _mm512_set1_pd(q.z());
  const __m512d vr2 = _mm512_set1_pd(r2);
  const __m256i vself = _mm256_set1_epi32(static_cast<int>(self));
  for (std::size_t j = begin; j < end; j += 8) {
    const std::size_t left = end - j;
    const __mmask8 lanes = left >= 8 ? __mmask8(0xFF) : __mmask8((1u << left) - 1);
    const __m512d dx = _mm512_sub_pd(qx, _mm512_maskz_loadu_pd(lanes, s.x + j));
    const __m512d dy = _mm512_sub_pd(qy, _mm512_maskz_loadu_pd(lanes, s.y + j));
    const __m512d dz = _mm512_sub_pd(qz, _mm512_maskz_loadu_pd(lanes, s.z + j));
    const __m512d d2 =
        _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy)), _mm512_mul_pd(dz, dz));
    const __m256i ids = _mm256_maskz_loadu_epi32(lanes, s.id + j);
    const __mmask8 hit = _mm512_mask_cmp_pd_mask(lanes, d2, vr2, _CMP_LE_OQ) & _mm256_cmpneq_epi32_mask(ids, vself);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(out), _mm256_maskz_compress_epi32(hit, ids));
    out += __builtin_popcount(hit);
  }
  return out;
}
#endif

// The kernel the backends call: SIMD where built for it, scalar otherwise.
template <class Real>
inline Index* gather_candidates(SoaView<Real> s, std::size_t begin, std::size_t end, const Vec3<Real>& q, Real r2,
                                Index self, Index* out) {
#if SOFTLAB_HAVE_AVX512
  return gather_simd(s, begin, end, q, r2, self, out);
#else
  return gather_scalar(s, begin, end, q, r2, self, out);
#endif
}

}  // namespace softlab::neighbors
