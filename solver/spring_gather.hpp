// The first half of the spring kernel (solver/spring_force.cpp): each spring's endpoint
// differences d = p_b − p_a and Δv = v_b − v_a, gathered from the points' coordinates
// (x0 y0 z0 x1 ...) into six arrays, one per component, for the vectorised arithmetic.
//
// Two implementations of one contract, tested against each other (tests/solver/kernels_test):
// scalar loads, and AVX-512 (F + VL) in double when the build targets it, which loads each
// endpoint whole (point_simd::load3_next, or load3 in a block with the last point) and
// transposes eight springs' differences in registers, for fewer loads and instructions than the
// scalar loop.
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
// Eight springs' differences, each endpoint loaded by Load (point_simd::load3 or load3_next).
template <__m256d (*Load)(const double*)>
inline void eight_differences(const Index* __restrict ab, const double* __restrict xs,
                              const double* __restrict vs, __m256d (&dp)[8], __m256d (&dv)[8]) {
  for (int j = 0; j < 8; ++j) {
    const double* xa = xs + 3 * std::size_t{ab[2 * j]};
    const double* xb = xs + 3 * std::size_t{ab[2 * j + 1]};
    const double* va = vs + (xa - xs);
    const double* vb = vs + (xb - xs);
    dp[j] = _mm256_sub_pd(Load(xb), Load(xa));
    dv[j] = _mm256_sub_pd(Load(vb), Load(va));
  }
}

// points: how many points xs and vs hold. A block of eight springs none of which ends at the
// last point loads each endpoint in one instruction (load3_next); a block that has it loads
// every endpoint in two, so no load reads past the arrays.
inline void gather_differences_simd(const Index* __restrict ab, const double* __restrict xs,
                                    const double* __restrict vs, std::size_t n, std::size_t points,
                                    Differences<double> d) {
  using point_simd::transpose8x3;
  const auto last = static_cast<Index>(points - 1);
  std::size_t k = 0;
  for (; k + 8 <= n; k += 8) {
    __m256d dp[8], dv[8];
    if (!point_simd::any_is<16>(ab + 2 * k, last))
      eight_differences<point_simd::load3_next>(ab + 2 * k, xs, vs, dp, dv);
    else
      eight_differences<point_simd::load3>(ab + 2 * k, xs, vs, dp, dv);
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
// otherwise. xs and vs hold `points` points.
template <class Real>
inline void gather_differences(const Index* ab, const Real* xs, const Real* vs, std::size_t n,
                               [[maybe_unused]] std::size_t points, Differences<Real> d) {
#if SOFTLAB_POINT_AVX512
  if constexpr (std::is_same_v<Real, double>) {
    if (point_simd::enabled()) {
      gather_differences_simd(ab, xs, vs, n, points, d);
      return;
    }
  }
#endif
  gather_differences_scalar<Real>(ab, xs, vs, n, d);
}

}  // namespace softlab
