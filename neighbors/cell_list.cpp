// SPDX-License-Identifier: MIT
#include "neighbors/cell_list.hpp"

#include "neighbors/distance_kernels.hpp"
#include "neighbors/prefix_sum.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>

#include <cmath>

namespace softlab::neighbors {

namespace {
constexpr std::size_t kBuildGrain = 2048;  // points per task at least
}  // namespace

template <class Real>
void CellList<Real>::build(std::span<const Vec3<Real>> pts, const Vec3d& origin, const Vec3d& cell,
                           std::size_t max_cells) {
  const std::size_t n = pts.size();
  Vec3d inv;
  double total = 1;
  const Box<Real> box = n ? bounds_of(pts) : Box<Real>{Vec3<Real>::Zero(), Vec3<Real>::Zero()};
  for (int a = 0; a < 3; ++a) {
    inv[a] = 1.0 / cell[a];
    const double hi = static_cast<double>(box.hi[a]);
    dims_[a] = n ? static_cast<std::int64_t>(std::floor((hi - origin[a]) * inv[a])) + 1 : 1;
    dims_[a] = std::max<std::int64_t>(dims_[a], 1);
    total *= static_cast<double>(dims_[a]);
  }
  if (total > static_cast<double>(max_cells))
    throw InputError("cell grid of " + std::to_string(dims_[0]) + " x " + std::to_string(dims_[1]) + " x " +
                     std::to_string(dims_[2]) + " cells is too large (limit " + std::to_string(max_cells) +
                     "); use larger cells");
  const std::size_t cells = static_cast<std::size_t>(total);
  origin_ = origin;
  inv_cell_ = inv;

  // The per-point loops use the static partitioner: contiguous shares of the points, one per
  // thread, like the solver's passes (see kSlowestCellAxis and check_finite, neighbor_search.cpp).
  std::vector<Index>& cell_of_point = cell_of_point_;
  cell_of_point.resize(n);
  tbb::parallel_for(
      tbb::blocked_range<std::size_t>(0, n, kBuildGrain),
      [&](const auto& r) {
        for (std::size_t i = r.begin(); i != r.end(); ++i) {
          std::int64_t c[3];
          for (int a = 0; a < 3; ++a)
            c[a] = std::clamp<std::int64_t>(cell_coord(pts[i][a], origin[a], inv[a]), 0, dims_[a] - 1);
          cell_of_point[i] = static_cast<Index>(row(c[1], c[2]) + c[0]);
        }
      },
      tbb::static_partitioner());
  // Stable counting sort by cell. Cell c's count goes to cell_start_[c + 1], which the prefix
  // sum turns into c's first slot; placing the points then moves it on to c's end, which is the
  // next cell's start, so cell_start_[c] ends as c's first slot with no second array.
  cell_start_.assign(cells + 1, 0);
  for (std::size_t i = 0; i < n; ++i) ++cell_start_[cell_of_point[i] + 1];
  occupied_ = exclusive_prefix_sum(cell_start_.data() + 1, cells);
  ids_.resize(n);
  for (std::size_t i = 0; i < n; ++i) ids_[cell_start_[cell_of_point[i] + 1]++] = static_cast<Index>(i);
  xs_.resize(n);
  ys_.resize(n);
  zs_.resize(n);
  cell_of_.resize(n);
  tbb::parallel_for(
      tbb::blocked_range<std::size_t>(0, n, kBuildGrain),
      [&](const auto& r) {
        for (std::size_t s = r.begin(); s != r.end(); ++s) {
          const Vec3<Real>& p = pts[ids_[s]];
          xs_[s] = p.x();
          ys_[s] = p.y();
          zs_[s] = p.z();
          cell_of_[s] = cell_of_point[ids_[s]];
        }
      },
      tbb::static_partitioner());
}

// Calls emit(sorted position, first, last) with the neighbours (unsorted) of every sorted
// position in [lo, hi), in order.
template <class Real>
template <class Emit>
void CellList<Real>::scan_block(std::size_t lo, std::size_t hi, Real radius, const std::array<int, 3>& reach,
                                Emit&& emit) const {
  const Real r2 = radius * radius;
  const SoaView<Real> soa{xs_.data(), ys_.data(), zs_.data(), ids_.data()};
  std::vector<Index> scratch;
  std::vector<std::pair<std::size_t, std::size_t>> runs;  // the stencil's 9 rows as sorted ranges
  Index current = std::numeric_limits<Index>::max();
  for (std::size_t s = lo; s < hi; ++s) {
    if (cell_of_[s] != current) {  // the stencil's runs, once per cell
      current = cell_of_[s];
      const std::int64_t cx = current % dims_[0];
      const std::int64_t cz = (current / dims_[0]) % dims_[2];
      const std::int64_t cy = current / (dims_[0] * dims_[2]);
      const std::int64_t x0 = std::max<std::int64_t>(cx - reach[0], 0);
      const std::int64_t x1 = std::min<std::int64_t>(cx + reach[0], dims_[0] - 1);
      runs.clear();
      std::size_t candidates = 0;
      for (std::int64_t y = std::max<std::int64_t>(cy - reach[1], 0);
           y <= std::min<std::int64_t>(cy + reach[1], dims_[1] - 1); ++y)
        for (std::int64_t z = std::max<std::int64_t>(cz - reach[2], 0);
             z <= std::min<std::int64_t>(cz + reach[2], dims_[2] - 1); ++z) {
          const std::int64_t first_cell = row(y, z);
          const std::size_t begin = cell_start_[static_cast<std::size_t>(first_cell + x0)];
          const std::size_t end = cell_start_[static_cast<std::size_t>(first_cell + x1 + 1)];
          if (end > begin) runs.emplace_back(begin, end);
          candidates += end - begin;
        }
      if (scratch.size() < candidates + 16) scratch.resize(candidates + 16);
    }
    const Vec3<Real> q(xs_[s], ys_[s], zs_[s]);
    Index* first = scratch.data();
    Index* last = first;
    for (const auto& [begin, end] : runs) last = gather_candidates(soa, begin, end, q, r2, ids_[s], last);
    emit(s, first, last);
  }
}

template <class Real>
void CellList<Real>::query_all(Real radius, const std::array<int, 3>& reach, Csr& out, bool pinned) const {
  // Lists in cell order, into the caller's order by the builder.
  builder_.build(
      ids_.size(), out,
      [&](std::size_t lo, std::size_t hi, OrderedCsrBuilder::Writer& w) {
        scan_block(lo, hi, radius, reach,
                   [&](std::size_t s, const Index* first, const Index* last) { w.add(ids_[s], first, last); });
      },
      pinned);
}

template <class Real>
void CellList<Real>::query_pairs(Real threshold, const std::array<int, 3>& reach, std::vector<PointPair>& out) const {
  const std::size_t n = ids_.size();
  constexpr std::size_t kBlock = OrderedCsrBuilder::kBlock;
  std::vector<std::vector<PointPair>> buffers((n + kBlock - 1) / kBlock);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, buffers.size()), [&](const auto& r) {
    for (std::size_t b = r.begin(); b != r.end(); ++b)
      scan_block(b * kBlock, std::min(n, (b + 1) * kBlock), threshold, reach,
                 [&](std::size_t s, Index* first, Index* last) {
                   const Index i = ids_[s];
                   sort_list(first, last);
                   for (const Index* j = std::upper_bound(first, last, i); j < last; ++j) buffers[b].push_back({i, *j});
                 });
  });
  out.clear();
  for (const auto& buf : buffers) out.insert(out.end(), buf.begin(), buf.end());
  std::sort(out.begin(), out.end(),
            [](const PointPair& a, const PointPair& b) { return a.i != b.i ? a.i < b.i : a.j < b.j; });
}

template <class Real>
void CellList<Real>::query_points(std::span<const Vec3<Real>> queries, Real radius, const std::array<double, 3>& reach,
                                  Csr& out) const {
  const Real r2 = radius * radius;
  const SoaView<Real> soa{xs_.data(), ys_.data(), zs_.data(), ids_.data()};
  const Index none = std::numeric_limits<Index>::max();  // an outside point is no indexed point
  build_csr_parallel(queries.size(), out, [&](std::size_t k, std::vector<Index>& list) {
    const Vec3<Real>& q = queries[k];
    std::int64_t lo[3], hi[3];
    for (int a = 0; a < 3; ++a) {
      // The cell the query would fall in, unclamped (it may lie outside the grid); one far
      // outside touches no cell, and is decided in double before any cast to an integer.
      const double c = std::floor((static_cast<double>(q[a]) - origin_[a]) * inv_cell_[a]);
      const double last = static_cast<double>(dims_[a] - 1);
      if (!(c >= -reach[a] && c <= last + reach[a])) return;
      lo[a] = static_cast<std::int64_t>(std::max(c - reach[a], 0.0));
      hi[a] = static_cast<std::int64_t>(std::min(c + reach[a], last));
    }
    std::size_t candidates = 0;
    for (std::int64_t y = lo[1]; y <= hi[1]; ++y)
      for (std::int64_t z = lo[2]; z <= hi[2]; ++z) {
        const std::int64_t first_cell = row(y, z);
        candidates += cell_start_[static_cast<std::size_t>(first_cell + hi[0] + 1)] -
                      cell_start_[static_cast<std::size_t>(first_cell + lo[0])];
      }
    const std::size_t start = list.size();
    list.resize(start + candidates + 16);  // the SIMD kernel stores whole vectors
    Index* first = list.data() + start;
    Index* last = first;
    for (std::int64_t y = lo[1]; y <= hi[1]; ++y)
      for (std::int64_t z = lo[2]; z <= hi[2]; ++z) {
        const std::int64_t first_cell = row(y, z);
        last = gather_candidates(soa, cell_start_[static_cast<std::size_t>(first_cell + lo[0])],
                                 cell_start_[static_cast<std::size_t>(first_cell + hi[0] + 1)], q, r2, none, last);
      }
    sort_list(first, last);
    list.resize(static_cast<std::size_t>(last - list.data()));
  });
}

template <class Real>
std::size_t CellList<Real>::memory_bytes() const {
  const std::size_t scratch = builder_.memory_bytes() + cell_of_point_.capacity() * sizeof(Index);
  return (cell_start_.capacity() + cell_of_.capacity() + ids_.capacity()) * sizeof(Index) +
         (xs_.capacity() + ys_.capacity() + zs_.capacity()) * sizeof(Real) + scratch;
}

template class CellList<float>;
template class CellList<double>;

}  // namespace softlab::neighbors
