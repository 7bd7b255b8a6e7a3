#include "neighbors/neighbor_search.hpp"

#include "neighbors/brute.hpp"
#include "neighbors/compact_grid.hpp"
#include "neighbors/dynamic_grid.hpp"
#include "neighbors/kdtree.hpp"
#include "neighbors/octomap_search.hpp"
#include "neighbors/octree.hpp"
#include "neighbors/spatial_hash.hpp"

#include <array>
#include <cmath>
#include <vector>

namespace softlab::neighbors {

namespace {
constexpr std::array<std::string_view, 7> kNames{"brute", "octree", "octomap", "hash",
                                                 "grid",  "kdtree", "dynamic_grid"};
}

template <class Real>
void NeighborSearch<Real>::build(std::span<const Vec3<Real>> points, Real radius) {
  if (!(radius > 0) || !std::isfinite(radius))
    throw InputError(std::string(name()) + ": radius must be positive and finite (got " +
                     std::to_string(radius) + ")");
  for (std::size_t i = 0; i < points.size(); ++i)
    if (!points[i].allFinite())
      throw InputError(std::string(name()) + ": point " + std::to_string(i) +
                       " has a non-finite coordinate");
  points_ = points;
  radius_ = radius;
  do_build();
}

template <class Real>
double NeighborSearch<Real>::estimated_entries() const {
  const std::size_t n = points_.size();
  const double all = static_cast<double>(n) * static_cast<double>(n > 0 ? n - 1 : 0);
  if (all <= kMaxEntries) return all;  // cannot exceed the limit whatever the radius
  // Neighbours of up to 64 evenly spaced points among up to 4,096 evenly spaced others,
  // scaled to the whole set: about 260,000 distance tests.
  const Real r2 = radius_ * radius_;
  const std::size_t queries = std::min<std::size_t>(64, n), others = std::min<std::size_t>(4096, n);
  double hits = 0;
  std::vector<Vec3<Real>> sample(others);  // gathered once: no division in the inner loop
  for (std::size_t k = 0; k < others; ++k) sample[k] = points_[k * n / others];
  for (std::size_t q = 0; q < queries; ++q) {
    const Vec3<Real>& p = points_[q * n / queries];
    std::size_t count = 0;
    for (const Vec3<Real>& o : sample) count += distance2(p, o) <= r2;
    hits += static_cast<double>(count);
  }
  return hits / static_cast<double>(queries) * static_cast<double>(n) / static_cast<double>(others) *
         static_cast<double>(n);
}

template <class Real>
void NeighborSearch<Real>::query_all(Csr& out) const {
  check_answer_size();
  do_query_all(out);
}

template <class Real>
void NeighborSearch<Real>::check_answer_size() const {
  const double estimate = estimated_entries();
  if (estimate > kMaxEntries)
    throw InputError(std::string(name()) + ": radius " + std::to_string(radius_) + " over " +
                     std::to_string(points_.size()) + " points would give about " +
                     std::to_string(static_cast<long long>(estimate)) + " neighbour entries (" +
                     std::to_string(static_cast<long long>(estimate * 4 / 1e9)) +
                     " GB), more than the limit of 2^31; use a smaller radius");
}

template <class Real>
void NeighborSearch<Real>::query_pairs(Real threshold, std::vector<PointPair>& out) const {
  if (!(threshold > 0) || !(threshold <= radius_))
    throw InputError(std::string(name()) + ": pair threshold must be in (0, radius]");
  Csr lists;
  query_all(lists);
  out.clear();
  const Real t2 = threshold * threshold;
  for (std::size_t i = 0; i < lists.rows(); ++i)
    for (Index j : lists.row(i))
      if (j > i && distance2(points_[i], points_[j]) <= t2) out.push_back({static_cast<Index>(i), j});
}

std::span<const std::string_view> backend_names() { return kNames; }

template <class Real>
std::unique_ptr<NeighborSearch<Real>> make_neighbor_search(std::string_view name,
                                                           const BackendOptions& options) {
  if (name == "brute") return std::make_unique<BruteForce<Real>>();
  if (name == "octree") return std::make_unique<Octree<Real>>();
  if (name == "octomap") return std::make_unique<OctomapSearch<Real>>();
  if (name == "hash") return std::make_unique<SpatialHash<Real>>(options.hash_table_size);
  if (name == "grid") return std::make_unique<CompactGrid<Real>>();
  if (name == "kdtree") return std::make_unique<KdTree<Real>>(options.kdtree_leaf_size);
  if (name == "dynamic_grid") return std::make_unique<DynamicGrid<Real>>(options.dynamic_cell_size);
  std::string names;
  for (auto n : kNames) names += (names.empty() ? "" : ", ") + std::string(n);
  throw InputError("unknown neighbour-search backend '" + std::string(name) +
                   "' (available: " + names + ")");
}

template class NeighborSearch<float>;
template class NeighborSearch<double>;
template std::unique_ptr<NeighborSearch<float>> make_neighbor_search<float>(std::string_view, const BackendOptions&);
template std::unique_ptr<NeighborSearch<double>> make_neighbor_search<double>(std::string_view, const BackendOptions&);

}  // namespace softlab::neighbors
