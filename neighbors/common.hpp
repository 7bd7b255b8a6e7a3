// SPDX-License-Identifier: MIT
// Helpers the backends share: bounds of a point array and cell coordinates.
#pragma once

#include "core/types.hpp"
#include "neighbors/sort_kernels.hpp"  // sort_list

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>
#include <tbb/partitioner.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace softlab::neighbors {

template <class Real>
struct Box {
  Vec3<Real> lo = Vec3<Real>::Constant(std::numeric_limits<Real>::infinity());
  Vec3<Real> hi = Vec3<Real>::Constant(-std::numeric_limits<Real>::infinity());
  void add(const Vec3<Real>& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  void add(const Box& b) {
    lo = lo.cwiseMin(b.lo);
    hi = hi.cwiseMax(b.hi);
  }
  [[nodiscard]] bool empty() const { return !(lo.x() <= hi.x()); }
};

// Axis-aligned bounds of the points (parallel; min/max are exact in any order), read in the
// contiguous per-thread shares the solver writes them in (see check_finite, neighbor_search.cpp).
template <class Real>
Box<Real> bounds_of(std::span<const Vec3<Real>> pts) {
  return tbb::parallel_reduce(
      tbb::blocked_range<std::size_t>(0, pts.size(), 4096), Box<Real>{},
      [&](const tbb::blocked_range<std::size_t>& r, Box<Real> b) {
        for (std::size_t i = r.begin(); i != r.end(); ++i) b.add(pts[i]);
        return b;
      },
      [](Box<Real> a, const Box<Real>& b) {
        a.add(b);
        return a;
      },
      tbb::static_partitioner());
}

// ⌊(x − origin) / cell⌋ computed in double, so that a cell never splits points that are
// within `cell` of each other by more than one index, whatever Real is.
template <class Real>
inline std::int64_t cell_coord(Real x, double origin, double inv_cell) {
  return static_cast<std::int64_t>(std::floor((static_cast<double>(x) - origin) * inv_cell));
}

// A cell edge at least `radius` with margin for rounding: two points whose Real squared
// distance passes the radius test lie at most one cell apart along every axis, even when the
// test itself rounded up (float) and the cell index is computed from large coordinates.
template <class Real>
inline double safe_cell_size(Real radius, const Box<Real>& box) {
  const double max_abs = std::max(box.lo.cwiseAbs().maxCoeff(), box.hi.cwiseAbs().maxCoeff());
  return static_cast<double>(radius) * (1.0 + 16.0 * std::numeric_limits<Real>::epsilon()) +
         16.0 * std::numeric_limits<double>::epsilon() * max_abs;
}

}  // namespace softlab::neighbors
