// SPDX-License-Identifier: MIT
// `octomap` — the same question answered through OctoMap 1.9's octree. Points are keyed to
// voxels of edge ≥ h with OcTree::coordToKeyChecked (relative to the points' box centre, so
// the 16-bit keys reach), every occupied voxel is inserted into the OcTree, and a query looks
// up its 27 neighbouring voxel keys with OcTree::search (an octree descent) before testing the
// points stored for each voxel found. Its speed is whatever OctoMap's octree gives.
#pragma once

#include "neighbors/neighbor_search.hpp"

#include <memory>

namespace softlab::neighbors {

template <class Real>
class OctomapSearch final : public NeighborSearch<Real> {
 public:
  explicit OctomapSearch(const BackendOptions& = {});
  ~OctomapSearch() override;
  [[nodiscard]] std::string_view name() const override { return "octomap"; }
  [[nodiscard]] std::size_t memory_bytes() const override;

 protected:
  void do_build() override;
  void do_query_all(Csr& out) const override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace softlab::neighbors
