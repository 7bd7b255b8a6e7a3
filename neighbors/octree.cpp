// SPDX-License-Identifier: MIT
#include "neighbors/octree.hpp"

#include "neighbors/common.hpp"
#include "neighbors/csr_builder.hpp"

#include <numeric>

namespace softlab::neighbors {

template <class Real>
void Octree<Real>::do_build() {
  const auto pts = this->points_;
  nodes_.clear();
  order_.resize(pts.size());
  std::iota(order_.begin(), order_.end(), Index(0));
  if (pts.empty()) return;
  const Box<Real> box = bounds_of(pts);
  nodes_.push_back({box.lo, box.hi, 0, 0, static_cast<Index>(pts.size())});
  split(0, 0);
  sorted_.resize(pts.size());
  for (std::size_t k = 0; k < order_.size(); ++k) sorted_[k] = pts[order_[k]];
}

template <class Real>
Index Octree<Real>::split(Index node, int depth) {
  const Node n = nodes_[node];
  if (n.end - n.begin <= kLeafSize || depth >= kMaxDepth) return node;
  const Vec3<Real> mid = (n.lo + n.hi) / Real(2);
  const auto pts = this->points_;
  // Partition [begin, end) by x, then each half by y, then each quarter by z: octant order.
  Index bounds[9];
  bounds[0] = n.begin;
  bounds[8] = n.end;
  const auto part = [&](Index b, Index e, int axis) {
    return static_cast<Index>(
        std::partition(order_.begin() + b, order_.begin() + e, [&](Index i) { return pts[i][axis] < mid[axis]; }) -
        order_.begin());
  };
  bounds[4] = part(bounds[0], bounds[8], 0);
  bounds[2] = part(bounds[0], bounds[4], 1);
  bounds[6] = part(bounds[4], bounds[8], 1);
  for (int q = 0; q < 8; q += 2) bounds[q + 1] = part(bounds[q], bounds[q + 2], 2);
  const Index first = static_cast<Index>(nodes_.size());
  nodes_[node].first_child = first;
  for (int c = 0; c < 8; ++c) {
    Node child;
    for (int a = 0; a < 3; ++a) {
      const bool upper = (c >> (2 - a)) & 1;  // bit 2: x, bit 1: y, bit 0: z
      child.lo[a] = upper ? mid[a] : n.lo[a];
      child.hi[a] = upper ? n.hi[a] : mid[a];
    }
    child.begin = bounds[c];
    child.end = bounds[c + 1];
    nodes_.push_back(child);
  }
  for (int c = 0; c < 8; ++c) split(first + c, depth + 1);
  return node;
}

template <class Real>
void Octree<Real>::do_query_all(Csr& out) const {
  const auto pts = this->points_;
  const Real r = this->radius_, r2 = r * r;
  build_csr_parallel(pts.size(), out, [&](std::size_t i, std::vector<Index>& list) {
    const Vec3<Real> p = pts[i];
    // The query box is widened by a few ulps so that a point the rounded distance test accepts
    // (ties at the radius included) is never cut off by a rounded box bound.
    const Real pad = r + Real(8) * std::numeric_limits<Real>::epsilon() * (p.cwiseAbs().maxCoeff() + r);
    const Vec3<Real> qlo = p.array() - pad, qhi = p.array() + pad;
    const std::size_t start = list.size();
    Index stack[8 * kMaxDepth + 8];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const Node& n = nodes_[stack[--top]];
      // Box against box: skip nodes the query box does not touch.
      if ((n.lo.array() > qhi.array()).any() || (n.hi.array() < qlo.array()).any()) continue;
      if (n.first_child != 0) {
        for (Index c = 0; c < 8; ++c)
          if (nodes_[n.first_child + c].end > nodes_[n.first_child + c].begin) stack[top++] = n.first_child + c;
        continue;
      }
      for (Index k = n.begin; k < n.end; ++k)
        if (order_[k] != i && distance2(p, sorted_[k]) <= r2) list.push_back(order_[k]);
    }
    sort_list(list.data() + start, list.data() + list.size());
  });
}

template <class Real>
std::size_t Octree<Real>::memory_bytes() const {
  return nodes_.capacity() * sizeof(Node) + order_.capacity() * sizeof(Index) + sorted_.capacity() * sizeof(Vec3<Real>);
}

template class Octree<float>;
template class Octree<double>;

}  // namespace softlab::neighbors
