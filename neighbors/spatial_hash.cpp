// SPDX-License-Identifier: MIT
#include "neighbors/spatial_hash.hpp"

#include "neighbors/common.hpp"
#include "neighbors/csr_builder.hpp"

#include <tbb/parallel_for.h>

#include <cmath>

namespace softlab::neighbors {

namespace {
std::int64_t positive_mod(std::int64_t a, std::int64_t m) {
  const std::int64_t r = a % m;
  return r < 0 ? r + m : r;
}
}  // namespace

template <class Real>
std::int64_t SpatialHash<Real>::bucket(std::int64_t cx, std::int64_t cy, std::int64_t cz) const {
  return (positive_mod(cx, ht_) * ht_ + positive_mod(cy, ht_)) * ht_ + positive_mod(cz, ht_);
}

template <class Real>
void SpatialHash<Real>::do_build() {
  const auto pts = this->points_;
  const std::size_t n = pts.size();
  // HT ≈ ∛n (seed 4.5), at least 1, at most 1024 per axis.
  ht_ = requested_ht_ > 0 ? requested_ht_ : std::clamp<std::int64_t>(std::llround(std::cbrt(double(n))), 1, 1024);
  const Box<Real> box = n ? bounds_of(pts) : Box<Real>{Vec3<Real>::Zero(), Vec3<Real>::Zero()};
  double cell = 2.0 * safe_cell_size(this->radius_, box);  // cells of 2h
  // Cells are counted from the origin as in the seed (so negative cells occur), unless the
  // coordinates are so large that cell indices would lose integer precision; then from the
  // box's centre, and with cells no smaller than extent / 2^40.
  const double max_abs = std::max(box.lo.cwiseAbs().maxCoeff(), box.hi.cwiseAbs().maxCoeff());
  const double extent = static_cast<double>((box.hi - box.lo).maxCoeff());
  cell = std::max(cell, extent / 1099511627776.0);
  origin_ =
      max_abs / cell < 1099511627776.0 ? Vec3d::Zero() : Vec3d(((box.lo + box.hi) / Real(2)).template cast<double>());
  inv_cell_ = 1.0 / cell;
  cells_.resize(n);
  tbb::parallel_for(std::size_t(0), n, [&](std::size_t i) {
    for (int a = 0; a < 3; ++a) cells_[i][a] = cell_coord(pts[i][a], origin_[a], inv_cell_);
  });
  const std::size_t buckets = static_cast<std::size_t>(ht_ * ht_ * ht_);
  buckets_.offsets.assign(buckets + 1, 0);
  std::vector<Index> bucket_of(n);
  for (std::size_t i = 0; i < n; ++i) {
    bucket_of[i] = static_cast<Index>(bucket(cells_[i][0], cells_[i][1], cells_[i][2]));
    ++buckets_.offsets[bucket_of[i] + 1];
  }
  for (std::size_t b = 0; b < buckets; ++b) buckets_.offsets[b + 1] += buckets_.offsets[b];
  buckets_.items.resize(n);
  std::vector<Index> fill(buckets_.offsets.begin(), buckets_.offsets.end() - 1);
  for (std::size_t i = 0; i < n; ++i) buckets_.items[fill[bucket_of[i]]++] = static_cast<Index>(i);
  sorted_.resize(n);
  for (std::size_t k = 0; k < n; ++k) sorted_[k] = pts[buckets_.items[k]];
}

template <class Real>
void SpatialHash<Real>::do_query_all(Csr& out) const {
  const auto pts = this->points_;
  const Real r2 = this->radius_ * this->radius_;
  build_csr_parallel(pts.size(), out, [&](std::size_t i, std::vector<Index>& list) {
    const Vec3<Real> p = pts[i];
    const auto& c = cells_[i];
    std::int64_t seen[27];
    int count = 0;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const std::int64_t b = bucket(c[0] + dx, c[1] + dy, c[2] + dz);
          if (std::find(seen, seen + count, b) == seen + count) seen[count++] = b;
        }
    const std::size_t start = list.size();
    for (int k = 0; k < count; ++k) {
      const std::size_t b = static_cast<std::size_t>(seen[k]);
      for (Index s = buckets_.offsets[b]; s < buckets_.offsets[b + 1]; ++s) {
        const Index j = buckets_.items[s];
        if (j != i && distance2(p, sorted_[s]) <= r2) list.push_back(j);
      }
    }
    sort_list(list.data() + start, list.data() + list.size());
  });
}

template <class Real>
std::size_t SpatialHash<Real>::memory_bytes() const {
  return (buckets_.offsets.capacity() + buckets_.items.capacity()) * sizeof(Index) +
         sorted_.capacity() * sizeof(Vec3<Real>) + cells_.capacity() * sizeof(cells_[0]);
}

template class SpatialHash<float>;
template class SpatialHash<double>;

}  // namespace softlab::neighbors
