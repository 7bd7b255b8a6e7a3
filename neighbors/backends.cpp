// SPDX-License-Identifier: MIT
// The table of backends. Adding one: its file pair in this folder, its #include and its line
// here (the property tests of tests/neighbors/backends_test.cpp and `softlab list` read this table).
#include "neighbors/brute.hpp"
#include "neighbors/compact_grid.hpp"
#include "neighbors/dynamic_grid.hpp"
#include "neighbors/kdtree.hpp"
#include "neighbors/octomap_search.hpp"
#include "neighbors/octree.hpp"
#include "neighbors/spatial_hash.hpp"

#include <array>

namespace softlab::neighbors {

namespace {

template <template <class> class Backend>
constexpr BackendInfo backend(std::string_view name, std::string_view doc) {
  return entry<NeighborSearch, BackendOptions, Backend>(name, doc);
}

constexpr std::array kBackends{
    backend<BruteForce>("brute", "the seed's AABB method: every point against every other; the reference"),
    backend<Octree>("octree", "the seed's point octree, box-against-box descent (4.1.2)"),
    backend<OctomapSearch>("octomap", "the same query through OctoMap 1.9 voxel keys"),
    backend<SpatialHash>("hash", "the seed's partitioning and hashing (4.1-4.4): 2h cells, HT^3 buckets"),
    backend<CompactGrid>("grid", "compact cell list, SIMD distance kernel and list sort: the fast one"),
    backend<KdTree>("kdtree", "nanoflann 1.4.3 kd-tree, queries in leaf order"),
    backend<DynamicGrid>("dynamic_grid", "the seed's collision grid (4.3): NP = cbrt(N) cells per axis"),
};

FactoryTable<BackendInfo>& table() {
  static FactoryTable<BackendInfo> t(kBackends, "neighbour-search backend");
  return t;
}

}  // namespace

const FactoryTable<BackendInfo>& backends() { return table(); }
const BackendInfo& add_backend(const BackendInfo& entry) { return table().add(entry); }

}  // namespace softlab::neighbors
