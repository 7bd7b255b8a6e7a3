// SPDX-License-Identifier: MIT
#include "neighbors/octomap_search.hpp"

#include "neighbors/common.hpp"
#include "neighbors/csr_builder.hpp"

#include <octomap/OcTree.h>

#include <unordered_map>

namespace softlab::neighbors {

template <class Real>
struct OctomapSearch<Real>::Impl {
  std::unique_ptr<octomap::OcTree> tree;
  Vec3d origin = Vec3d::Zero();
  std::vector<octomap::OcTreeKey> key_of;  // per point
  // Points of each occupied voxel, as a range of `order`.
  std::unordered_map<octomap::OcTreeKey, std::pair<Index, Index>, octomap::OcTreeKey::KeyHash> voxels;
  std::vector<Index> order;
  std::vector<Vec3<Real>> sorted;
};

template <class Real>
OctomapSearch<Real>::OctomapSearch(const BackendOptions&) : impl_(std::make_unique<Impl>()) {}

template <class Real>
OctomapSearch<Real>::~OctomapSearch() = default;

template <class Real>
void OctomapSearch<Real>::do_build() {
  Impl& m = *impl_;
  const auto pts = this->points_;
  const std::size_t n = pts.size();
  const Box<Real> box = n ? bounds_of(pts) : Box<Real>{Vec3<Real>::Zero(), Vec3<Real>::Zero()};
  // 16-bit keys: ±32768 voxels around the origin. Keep a margin of two voxels for the stencil.
  const double extent = static_cast<double>((box.hi - box.lo).maxCoeff());
  const double resolution = std::max(safe_cell_size(this->radius_, box), extent / 65000.0);
  m.origin = ((box.lo + box.hi) / Real(2)).template cast<double>();
  m.tree = std::make_unique<octomap::OcTree>(resolution);
  m.key_of.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3d p = pts[i].template cast<double>() - m.origin;
    if (!m.tree->coordToKeyChecked(p.x(), p.y(), p.z(), m.key_of[i]))
      throw InputError("octomap: point " + std::to_string(i) + " is outside the octree's key range");
  }
  // Group points by voxel (stable, so each voxel's points stay ascending).
  m.order.resize(n);
  for (std::size_t i = 0; i < n; ++i) m.order[i] = static_cast<Index>(i);
  const auto packed = [&](Index i) {
    const auto& k = m.key_of[i];
    return (std::uint64_t(k[0]) << 32) | (std::uint64_t(k[1]) << 16) | std::uint64_t(k[2]);
  };
  std::stable_sort(m.order.begin(), m.order.end(), [&](Index a, Index b) { return packed(a) < packed(b); });
  m.voxels.clear();
  m.voxels.reserve(n);
  for (Index s = 0; s < n;) {
    Index e = s;
    while (e < n && packed(m.order[e]) == packed(m.order[s])) ++e;
    const octomap::OcTreeKey& key = m.key_of[m.order[s]];
    m.tree->updateNode(key, true, true);  // occupied voxel; inner nodes updated below
    m.voxels.emplace(key, std::pair<Index, Index>{s, e});
    s = e;
  }
  m.tree->updateInnerOccupancy();
  m.sorted.resize(n);
  for (std::size_t k = 0; k < n; ++k) m.sorted[k] = pts[m.order[k]];
}

template <class Real>
void OctomapSearch<Real>::do_query_all(Csr& out) const {
  const Impl& m = *impl_;
  const auto pts = this->points_;
  const Real r2 = this->radius_ * this->radius_;
  build_csr_parallel(pts.size(), out, [&](std::size_t i, std::vector<Index>& list) {
    const std::size_t start = list.size();
    const octomap::OcTreeKey& c = m.key_of[i];
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const octomap::OcTreeKey key(static_cast<octomap::key_type>(c[0] + dx),
                                       static_cast<octomap::key_type>(c[1] + dy),
                                       static_cast<octomap::key_type>(c[2] + dz));
          if (m.tree->search(key) == nullptr) continue;  // no such voxel in the octree
          const auto it = m.voxels.find(key);
          if (it == m.voxels.end()) continue;
          for (Index s = it->second.first; s < it->second.second; ++s)
            if (m.order[s] != i && distance2(pts[i], m.sorted[s]) <= r2) list.push_back(m.order[s]);
        }
    sort_list(list.data() + start, list.data() + list.size());
  });
}

template <class Real>
std::size_t OctomapSearch<Real>::memory_bytes() const {
  const Impl& m = *impl_;
  if (!m.tree) return 0;
  return m.tree->memoryUsage() + m.key_of.capacity() * sizeof(octomap::OcTreeKey) +
         m.voxels.size() * (sizeof(octomap::OcTreeKey) + sizeof(std::pair<Index, Index>) + 16) +
         m.order.capacity() * sizeof(Index) + m.sorted.capacity() * sizeof(Vec3<Real>);
}

template class OctomapSearch<float>;
template class OctomapSearch<double>;

}  // namespace softlab::neighbors
