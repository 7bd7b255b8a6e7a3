// SPDX-License-Identifier: MIT
// `kdtree` — nanoflann's KD-tree (1.4.3) over the caller's points, one radius search per point,
// in the tree's leaf order.
// nanoflann's radius test is strict (d² < r²) and sums the squares in its own order, so the
// search runs with r² widened by a few ulps and every hit is re-tested with distance2(): the
// lists are then exactly those of every other backend.
#pragma once

#include "neighbors/csr_builder.hpp"
#include "neighbors/neighbor_search.hpp"

#include <memory>

namespace softlab::neighbors {

template <class Real>
class KdTree final : public NeighborSearch<Real> {
 public:
  // Leaf size chosen by measurement (bench/neighbors_bench.cpp, kdtree_leaf series, 100k
  // moving points, 2 threads, leaf-order queries: leaf 4: 115 ms, 8: 102 ms, 10: 99 ms,
  // 16: 95 ms, 32: 91 ms, 64: 96 ms).
  static constexpr std::size_t kDefaultLeafSize = 32;

  explicit KdTree(const BackendOptions& options = {});
  ~KdTree() override;
  [[nodiscard]] std::string_view name() const override { return "kdtree"; }
  [[nodiscard]] std::size_t memory_bytes() const override;

 protected:
  void do_build() override;
  void do_query_all(Csr& out) const override;

 private:
  struct Impl;
  std::size_t leaf_size_;
  std::unique_ptr<Impl> impl_;
  mutable OrderedCsrBuilder builder_;  // query scratch: one query at a time per object
};

}  // namespace softlab::neighbors
