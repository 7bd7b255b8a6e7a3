// SPDX-License-Identifier: MIT
// `octree` — the seed's point octree (4.1.2): the body's bounding box is split into eight
// children until a node holds at most `leaf_size` points; a query descends into every node
// whose box overlaps the query point's box [p − r, p + r] (box against box) and tests the
// points of the leaves it reaches.
#pragma once

#include "neighbors/neighbor_search.hpp"

namespace softlab::neighbors {

template <class Real>
class Octree final : public NeighborSearch<Real> {
 public:
  static constexpr std::size_t kLeafSize = 16;
  static constexpr int kMaxDepth = 21;  // coincident points stop splitting here

  explicit Octree(const BackendOptions& = {}) {}
  [[nodiscard]] std::string_view name() const override { return "octree"; }
  [[nodiscard]] std::size_t memory_bytes() const override;

 protected:
  void do_build() override;
  void do_query_all(Csr& out) const override;

 private:
  struct Node {
    Vec3<Real> lo, hi;
    Index first_child = 0;     // 0: leaf (the root is never a child)
    Index begin = 0, end = 0;  // its points in order_
  };
  Index split(Index node, int depth);

  std::vector<Node> nodes_;
  std::vector<Index> order_;        // point indices, grouped by leaf
  std::vector<Vec3<Real>> sorted_;  // positions in order_
};

}  // namespace softlab::neighbors
