// SPDX-License-Identifier: MIT
// Branch-free sweeps, for passes over points that almost never find what they look for (the
// state check, the colliders' test before their response).
#pragma once

#include "solver/kernels/point_simd.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <type_traits>

namespace softlab::inline solver {

// How many i of [0, n) satisfy pred(i). An integer sum of the tests, which the compiler runs
// eight doubles at a time with no branch per item; a bool |= of the same tests stayed scalar,
// at twice the time, as did eight floating-point sums kept apart.
template <class Pred>
[[nodiscard]] std::size_t count_where(std::size_t n, Pred&& pred) {
  std::size_t count = 0;
  for (std::size_t i = 0; i < n; ++i) count += pred(i) ? 1 : 0;
  return count;
}

// The bounds of a block of points: the box around their positions, the largest magnitude of
// each velocity component, and whether every coordinate of both is finite (the bounds mean
// nothing otherwise). Min, max and magnitude are exact, and rounding is monotonic, so an
// expression that only grows with each coordinate (a plane's distance with each coordinate taken
// on the side its normal points away from, a squared speed) evaluated at the bounds, in the
// order a per-point test evaluates it, bounds that test's value at every point of the block.
template <class Real>
struct PointBox {
  Real lo[3], hi[3], v_max[3];
  bool finite;
};

#if SOFTLAB_POINT_AVX512
// One flat pass over the 3n coordinates of x and of v, 24 at a time (eight points in three
// vectors, lane l of vector j holding component (8j + l) mod 3), then over the lanes.
inline PointBox<double> point_box_simd(const double* x, const double* v, std::size_t n) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  __m512d lo[3], hi[3], vm[3];
  for (int j = 0; j < 3; ++j) {
    lo[j] = _mm512_set1_pd(inf);
    hi[j] = _mm512_set1_pd(-inf);
    vm[j] = _mm512_setzero_pd();
  }
  // The min and max drop a NaN, so the lanes keep whether every coordinate compared ordered (is
  // not NaN); an infinity stays in the bounds, and the box is finite only if they all are.
  __mmask8 ordered = 0xff;
  const std::size_t m = 3 * n;
  std::size_t k = 0;
  for (; k + 24 <= m; k += 24)
    for (int j = 0; j < 3; ++j) {
      const __m512d a = _mm512_loadu_pd(x + k + 8 * j), b = _mm512_loadu_pd(v + k + 8 * j);
      lo[j] = _mm512_min_pd(lo[j], a);
      hi[j] = _mm512_max_pd(hi[j], a);
      vm[j] = _mm512_max_pd(vm[j], _mm512_abs_pd(b));
      ordered = _mm512_mask_cmp_pd_mask(ordered, a, b, _CMP_ORD_Q);  // neither is NaN
    }
  alignas(64) double l[24], h[24], s[24];
  for (int j = 0; j < 3; ++j) {
    _mm512_store_pd(l + 8 * j, lo[j]);
    _mm512_store_pd(h + 8 * j, hi[j]);
    _mm512_store_pd(s + 8 * j, vm[j]);
  }
  PointBox<double> box{{inf, inf, inf}, {-inf, -inf, -inf}, {0, 0, 0}, ordered == 0xff};
  for (int i = 0; i < 24; ++i) {
    box.lo[i % 3] = std::min(box.lo[i % 3], l[i]);
    box.hi[i % 3] = std::max(box.hi[i % 3], h[i]);
    box.v_max[i % 3] = std::max(box.v_max[i % 3], s[i]);
  }
  for (; k < m; ++k) {  // the rest, coordinate k being component k mod 3 (the block starts at a point)
    box.lo[k % 3] = std::min(box.lo[k % 3], x[k]);
    box.hi[k % 3] = std::max(box.hi[k % 3], x[k]);
    box.v_max[k % 3] = std::max(box.v_max[k % 3], std::abs(v[k]));
    box.finite = box.finite && !std::isnan(x[k]) && !std::isnan(v[k]);
  }
  for (int c = 0; c < 3; ++c)
    box.finite = box.finite && std::isfinite(box.lo[c]) && std::isfinite(box.hi[c]) && std::isfinite(box.v_max[c]);
  return box;
}
#endif

// The bounds of points [0, n) of x and v (three coordinates each), where the build has the
// AVX-512 pass and it is enabled (double); none otherwise, and the callers test point by point.
template <class Real>
std::optional<PointBox<Real>> point_box([[maybe_unused]] const Real* x, [[maybe_unused]] const Real* v,
                                        [[maybe_unused]] std::size_t n) {
#if SOFTLAB_POINT_AVX512
  if constexpr (std::is_same_v<Real, double>)
    if (point_simd::enabled()) return point_box_simd(x, v, n);
#endif
  return std::nullopt;
}

}  // namespace softlab::solver
