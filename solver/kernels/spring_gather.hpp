// SPDX-License-Identifier: MIT
// The first half of the spring kernel (solver/spring_force.cpp): each spring's endpoint
// differences d = p_b − p_a and Δv = v_b − v_a, gathered from the points' coordinates
// (x0 y0 z0 x1 ...).
//
// Two forms, tested against each other through the kernel (tests/solver/kernels_test): scalar
// loads into six arrays, one per component, for the scalar twin's arithmetic; and, in AVX-512
// (F + VL) double builds, eight springs' differences in registers, each endpoint loaded whole
// (point_simd::load3_next, or load3 in a block with the last point), which the AVX-512 kernel
// transposes. Each difference is the one subtraction either way, so the two agree bit for bit.
#pragma once

#include "core/types.hpp"
#include "solver/kernels/point_simd.hpp"

#include <cstddef>

namespace softlab::inline solver {

template <class Real>
struct Differences {
  Real *dx, *dy, *dz, *dvx, *dvy, *dvz;
};

// d and Δv of springs [0, n), their ends a_k b_k at ab[2k], ab[2k + 1]. Kept scalar (no
// vectorisation): an AVX-512 kernel gathering single coordinates with vgatherdpd measured slower
// than scalar loads (the gathers held about 70 % of its profile).
template <class Real>
[[gnu::noinline, gnu::optimize("no-tree-vectorize")]] inline void gather_differences_scalar(const Index* __restrict ab,
                                                                                            const Real* __restrict xs,
                                                                                            const Real* __restrict vs,
                                                                                            std::size_t n,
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
inline void eight_differences(const Index* __restrict ab, const double* __restrict xs, const double* __restrict vs,
                              __m256d (&dp)[8], __m256d (&dv)[8]) {
  for (int j = 0; j < 8; ++j) {
    const double* xa = xs + 3 * std::size_t{ab[2 * j]};
    const double* xb = xs + 3 * std::size_t{ab[2 * j + 1]};
    const double* va = vs + (xa - xs);
    const double* vb = vs + (xb - xs);
    dp[j] = _mm256_sub_pd(Load(xb), Load(xa));
    dv[j] = _mm256_sub_pd(Load(vb), Load(va));
  }
}
#endif

}  // namespace softlab::solver
