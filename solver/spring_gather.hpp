// The first half of the spring kernel (solver/spring_force.cpp): each spring's endpoint
// differences d = p_b − p_a and Δv = v_b − v_a, gathered from the points' coordinates
// (x0 y0 z0 x1 ...) into six arrays, one per component, for the vectorised arithmetic.
//
// Two implementations of one contract, tested against each other (tests/solver/kernels_test):
// scalar loads, and AVX-512 (F + VL) in double when the build targets it, which loads each
// endpoint whole (point_simd::load3: its three coordinates, a zero) and transposes eight
// springs' differences in registers, for half the loads and instructions of the scalar loop.
// Each difference is the one subtraction either way, so the two agree bit for bit.
#pragma once

#include "solver/point_simd.hpp"
#include "solver/types.hpp"

#include <cstddef>
#include <type_traits>

namespace softlab {

template <class Real>
struct Differences {
  Real *dx, *dy, *dz, *dvx, *dvy, *dvz;
};

// d and Δv of springs [0, n), their ends a_k b_k at ab[2k], ab[2k + 1]. Kept scalar (no
// vectorisation): an AVX-512 kernel gathering single coordinates with vgatherdpd measured slower
// than scalar loads (the gathers held about 70 % of its profile).
template <class Real>
[[gnu::noinline, gnu::optimize("no-tree-vectorize")]] inline void gather_differences_scalar(
    const Index* __restrict ab, const Real* __restrict xs, const Real* __restrict vs, std::size_t n,
    Differences<Real> d) {
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t a = 3 * std::size_t{ab[2 * k]}, b = 3 * std::size_t{ab[2 * k + 1]};
    d.dx[k] = xs[b] - xs[a];
    d.dy[k] = xs[b + 1] - xs[a + 1];
    d.dz[k] = xs[b + 2] - xs[a + 2];
    d.dvx[k] = vs[b] - vs[a];
    d.dvy[k] = vs[b + 1] - vs[a + 1];
    d.dvz[k] = vs[b + 2] - vs[a + 2];
  }
}

#if SOFTLAB_POINT_AVX512
namespace spring_simd {

// Eight rows (c0 c1 c2 _) of 4 doubles into three vectors of 8: component 0, 1 and 2 of each row.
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

}  // namespace spring_simd

inline void gather_differences_simd(const Index* __restrict ab, const double* __restrict xs,
                                    const double* __restrict vs, std::size_t n, Differences<double> d) {
  using point_simd::load3;
  using spring_simd::transpose8x3;
  std::size_t k = 0;
  for (; k + 8 <= n; k += 8) {
    __m256d dp[8], dv[8];
    for (int j = 0; j < 8; ++j) {
      const double* xa = xs + 3 * std::size_t{ab[2 * (k + j)]};
      const double* xb = xs + 3 * std::size_t{ab[2 * (k + j) + 1]};
      const double* va = vs + (xa - xs);
      const double* vb = vs + (xb - xs);
      dp[j] = _mm256_sub_pd(load3(xb), load3(xa));
      dv[j] = _mm256_sub_pd(load3(vb), load3(va));
    }
    __m512d c0, c1, c2;
    transpose8x3(dp, c0, c1, c2);
    _mm512_storeu_pd(d.dx + k, c0);
    _mm512_storeu_pd(d.dy + k, c1);
    _mm512_storeu_pd(d.dz + k, c2);
    transpose8x3(dv, c0, c1, c2);
    _mm512_storeu_pd(d.dvx + k, c0);
    _mm512_storeu_pd(d.dvy + k, c1);
    _mm512_storeu_pd(d.dvz + k, c2);
  }
  if (k < n)
    gather_differences_scalar<double>(ab + 2 * k, xs, vs, n - k,
                                      {d.dx + k, d.dy + k, d.dz + k, d.dvx + k, d.dvy + k, d.dvz + k});
}
#endif

// The kernel the spring force uses: AVX-512 in double where built for it and enabled, scalar
// otherwise.
template <class Real>
inline void gather_differences(const Index* ab, const Real* xs, const Real* vs, std::size_t n, Differences<Real> d) {
#if SOFTLAB_POINT_AVX512
  if constexpr (std::is_same_v<Real, double>) {
    if (point_simd::enabled()) {
      gather_differences_simd(ab, xs, vs, n, d);
      return;
    }
  }
#endif
  gather_differences_scalar<Real>(ab, xs, vs, n, d);
}

}  // namespace softlab
