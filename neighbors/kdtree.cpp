// SPDX-License-Identifier: MIT
#include "neighbors/kdtree.hpp"

#include "neighbors/common.hpp"
#include "neighbors/csr_builder.hpp"

#include <nanoflann.hpp>

#include <limits>

namespace softlab::neighbors {

namespace {

// nanoflann's dataset adaptor over a span of Vec3.
template <class Real>
struct PointsAdaptor {
  std::span<const Vec3<Real>> pts;
  [[nodiscard]] std::size_t kdtree_get_point_count() const { return pts.size(); }
  [[nodiscard]] Real kdtree_get_pt(std::size_t i, std::size_t dim) const {
    return pts[i][static_cast<Eigen::Index>(dim)];
  }
  template <class Bbox>
  bool kdtree_get_bbox(Bbox&) const {
    return false;
  }
};

// Collects the indices that pass the project's exact test; nanoflann prunes with `widened`.
template <class Real>
struct ExactRadiusSet {
  std::span<const Vec3<Real>> pts;
  Vec3<Real> q;
  Index self;
  Real r2, widened;
  std::vector<Index>* out;
  [[nodiscard]] std::size_t size() const { return out->size(); }
  [[nodiscard]] bool full() const { return true; }
  [[nodiscard]] Real worstDist() const { return widened; }
  bool addPoint(Real, Index j) {
    if (j != self && distance2(q, pts[j]) <= r2) out->push_back(j);
    return true;
  }
};

}  // namespace

template <class Real>
struct KdTree<Real>::Impl {
  using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<Real, PointsAdaptor<Real>>,
                                                   PointsAdaptor<Real>, 3, Index>;
  PointsAdaptor<Real> adaptor;
  std::unique_ptr<Tree> tree;
};

template <class Real>
KdTree<Real>::KdTree(const BackendOptions& options)
    : leaf_size_(options.kdtree_leaf_size), impl_(std::make_unique<Impl>()) {}

template <class Real>
KdTree<Real>::~KdTree() = default;

template <class Real>
void KdTree<Real>::do_build() {
  impl_->adaptor.pts = this->points_;
  impl_->tree =
      std::make_unique<typename Impl::Tree>(3, impl_->adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(leaf_size_));
}

template <class Real>
void KdTree<Real>::do_query_all(Csr& out) const {
  const auto pts = this->points_;
  const Real r2 = this->radius_ * this->radius_;
  const Real widened =
      r2 * (Real(1) + Real(64) * std::numeric_limits<Real>::epsilon()) + std::numeric_limits<Real>::min();
  // Queries in the tree's leaf order (nanoflann's vAcc): consecutive searches walk the same
  // branches, which keeps the tree in cache; the builder puts the lists in the caller's order.
  const auto& leaf_order = impl_->tree->vAcc;
  builder_.build(pts.size(), out, [&](std::size_t lo, std::size_t hi, OrderedCsrBuilder::Writer& w) {
    std::vector<Index> list;
    for (std::size_t s = lo; s < hi; ++s) {
      const Index i = leaf_order[s];
      list.clear();
      ExactRadiusSet<Real> set{pts, pts[i], i, r2, widened, &list};
      impl_->tree->findNeighbors(set, pts[i].data(), nanoflann::SearchParams(32, 0, false));
      w.add(i, list.data(), list.data() + list.size());
    }
  });
}

template <class Real>
std::size_t KdTree<Real>::memory_bytes() const {
  return (impl_->tree ? impl_->tree->usedMemory(*impl_->tree) : 0) + builder_.memory_bytes();
}

template class KdTree<float>;
template class KdTree<double>;

}  // namespace softlab::neighbors
