// SPDX-License-Identifier: MIT
#include "neighbors/neighbor_search.hpp"

#include "neighbors/csr_builder.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>
#include <tbb/partitioner.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace softlab::neighbors {

namespace {

// The k-th of `count` indices spread over [0, n) by the Weyl sequence frac(k·step): spread in
// index space whatever the numbering means. A sample by stride would follow a spatial numbering
// (bodies are stored in breadth-first rings, solver/mesh/point_order.hpp), and a query taken
// from the same stride would find the sample's points of its own ring.
std::size_t spread_index(std::size_t k, double step, std::size_t n) {
  const double f = static_cast<double>(k) * step;
  return std::min(n - 1, static_cast<std::size_t>((f - std::floor(f)) * static_cast<double>(n)));
}

// Σ over `queries` sampled query points of their hits among `others` sampled indexed points,
// scaled to all of them: about 260,000 distance tests, gathered once (no division inside). When
// the queries are the indexed points themselves (same_set), a query does not count itself: an
// answer lists a point's neighbours without it.
template <class Real>
double sampled_entries(std::span<const Vec3<Real>> queries, std::span<const Vec3<Real>> points, Real radius,
                       bool same_set) {
  const std::size_t nq = queries.size(), n = points.size();
  const Real r2 = radius * radius;
  const std::size_t q_count = std::min<std::size_t>(64, nq), others = std::min<std::size_t>(4096, n);
  constexpr double kSampleStep = 0.6180339887498949, kQueryStep = 0.41421356237309515;  // φ − 1, √2 − 1
  double hits = 0;
  std::vector<Vec3<Real>> sample(others);
  std::vector<std::size_t> sample_index(others);
  for (std::size_t k = 0; k < others; ++k) {
    sample_index[k] = n == others ? k : spread_index(k, kSampleStep, n);
    sample[k] = points[sample_index[k]];
  }
  for (std::size_t q = 0; q < q_count; ++q) {
    const std::size_t qi = nq == q_count ? q : spread_index(q, kQueryStep, nq);
    const Vec3<Real>& p = queries[qi];
    std::size_t count = 0;
    for (std::size_t k = 0; k < others; ++k)
      count += distance2(p, sample[k]) <= r2 && !(same_set && sample_index[k] == qi);
    hits += static_cast<double>(count);
  }
  return hits / static_cast<double>(q_count) * static_cast<double>(n) / static_cast<double>(others) *
         static_cast<double>(nq);
}

// Throws naming the lowest point with a non-finite coordinate. The points are read in the
// contiguous shares the solver's per-point passes write them in (the static partitioner), so
// each core reads its own: a line another core has read costs its writer a round trip to that
// core the next time it is written (the integration writes every point every step).
template <class Real>
void check_finite(std::string_view who, std::string_view what, std::span<const Vec3<Real>> points) {
  const std::size_t n = points.size();
  const Real* p = n ? points[0].data() : nullptr;
  const std::size_t bad = tbb::parallel_reduce(
      tbb::blocked_range<std::size_t>(0, n, 2048), n,
      [&](const tbb::blocked_range<std::size_t>& r, std::size_t found) {
        // A coordinate times 0 is 0 unless it is NaN or infinite: an integer OR over the block,
        // which vectorises (a bool AND did not: 0.07 ms at 40,962 points against 0.016).
        unsigned any = 0;
        for (std::size_t k = 3 * r.begin(); k != 3 * r.end(); ++k) any |= static_cast<unsigned>(!(p[k] * 0 == Real(0)));
        if (any == 0) return found;
        std::size_t i = r.begin();
        while (points[i].allFinite()) ++i;
        return std::min(found, i);
      },
      [](std::size_t a, std::size_t b) { return std::min(a, b); }, tbb::static_partitioner());
  if (bad != n)
    throw InputError(std::string(who) + ": " + std::string(what) + " " + std::to_string(bad) +
                     " has a non-finite coordinate");
}

}  // namespace

template <class Real>
void NeighborSearch<Real>::build(std::span<const Vec3<Real>> points, Real radius, Finiteness finiteness) {
  if (!(radius > 0) || !std::isfinite(radius))
    throw InputError(std::string(name()) + ": radius must be positive and finite (got " + std::to_string(radius) + ")");
  if (finiteness == Finiteness::check) check_finite(name(), "point", points);
  points_ = points;
  radius_ = radius;
  do_build();
}

template <class Real>
double NeighborSearch<Real>::estimated_entries() const {
  const std::size_t n = points_.size();
  const double all = static_cast<double>(n) * static_cast<double>(n > 0 ? n - 1 : 0);
  if (all <= kMaxEntries) return all;  // cannot exceed the limit whatever the radius
  return sampled_entries(points_, points_, radius_, true);
}

template <class Real>
void NeighborSearch<Real>::query_all(Csr& out) const {
  check_answer_size(estimated_entries());
  do_query_all(out);
}

template <class Real>
void NeighborSearch<Real>::query_pairs(Real threshold, std::vector<PointPair>& out) const {
  if (!(threshold > 0) || !(threshold <= radius_))
    throw InputError(std::string(name()) + ": pair threshold must be in (0, radius]");
  check_answer_size(estimated_entries());
  do_query_pairs(threshold, out);
}

template <class Real>
void NeighborSearch<Real>::query_points(std::span<const Vec3<Real>> queries, Csr& out) const {
  check_finite(name(), "query point", queries);
  const double all = static_cast<double>(queries.size()) * static_cast<double>(points_.size());
  check_answer_size(all <= kMaxEntries ? all : sampled_entries(queries, points_, radius_, false));
  do_query_points(queries, out);
}

template <class Real>
void NeighborSearch<Real>::check_answer_size(double estimate) const {
  if (estimate > kMaxEntries)
    throw InputError(std::string(name()) + ": radius " + std::to_string(radius_) + " over " +
                     std::to_string(points_.size()) + " points would give about " +
                     std::to_string(static_cast<long long>(estimate)) + " neighbour entries (" +
                     std::to_string(static_cast<long long>(estimate * 4 / 1e9)) +
                     " GB), more than the limit of 2^31; use a smaller radius");
}

template <class Real>
void NeighborSearch<Real>::do_query_pairs(Real threshold, std::vector<PointPair>& out) const {
  Csr lists;
  do_query_all(lists);
  out.clear();
  const Real t2 = threshold * threshold;
  for (std::size_t i = 0; i < lists.rows(); ++i)
    for (Index j : lists.row(i))
      if (j > i && distance2(points_[i], points_[j]) <= t2) out.push_back({static_cast<Index>(i), j});
}

template <class Real>
void NeighborSearch<Real>::do_query_points(std::span<const Vec3<Real>> queries, Csr& out) const {
  const Real r2 = radius_ * radius_;
  build_csr_parallel(queries.size(), out, [&](std::size_t k, std::vector<Index>& list) {
    const Vec3<Real> q = queries[k];
    for (std::size_t j = 0; j < points_.size(); ++j)
      if (distance2(q, points_[j]) <= r2) list.push_back(static_cast<Index>(j));
  });
}

const BackendInfo& find_backend(std::string_view name) { return named_entry(backends(), name, backends().what()); }

template <class Real>
std::unique_ptr<NeighborSearch<Real>> make_neighbor_search(std::string_view name, const BackendOptions& options) {
  return find_backend(name).make<Real>(options);
}

template std::unique_ptr<NeighborSearch<float>> make_neighbor_search<float>(std::string_view, const BackendOptions&);
template std::unique_ptr<NeighborSearch<double>> make_neighbor_search<double>(std::string_view, const BackendOptions&);
template class NeighborSearch<float>;
template class NeighborSearch<double>;

}  // namespace softlab::neighbors
