// SPDX-License-Identifier: MIT
// One timed frame of neighbour search, build then all-points query: how both `softlab
// neighbors` and the neighbour benchmarks (bench/neighbors_bench.cpp) time a backend.
#pragma once

#include "neighbors/neighbor_search.hpp"

#include <chrono>

namespace softlab::inline run {

struct SearchTime {
  double build = 0, query = 0;  // seconds
  [[nodiscard]] double total() const { return build + query; }
};

template <class Real>
SearchTime timed_search(neighbors::NeighborSearch<Real>& search, std::span<const Vec3<Real>> points, Real radius,
                        Csr& out) {
  const auto t0 = std::chrono::steady_clock::now();
  search.build(points, radius);
  const auto t1 = std::chrono::steady_clock::now();
  search.query_all(out);
  const auto t2 = std::chrono::steady_clock::now();
  return {std::chrono::duration<double>(t1 - t0).count(), std::chrono::duration<double>(t2 - t1).count()};
}

}  // namespace softlab::run
