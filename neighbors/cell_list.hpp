// SPDX-License-Identifier: MIT
// The cell-list machinery shared by `grid` and `dynamic_grid`: points counting-sorted by cell
// (cells numbered x fastest, y slowest) into structure-of-arrays copies, and an all-points query
// that scans a (2k+1)³ stencil as (2k+1)² contiguous runs with the branch-free SIMD distance kernel.
//
// Exactness: the caller chooses cell sizes and a reach k per axis such that any two points
// passing the radius test are at most k cells apart (see safe_cell_size()).
#pragma once

#include "neighbors/common.hpp"
#include "neighbors/csr_builder.hpp"
#include "neighbors/neighbor_search.hpp"

#include <array>
#include <vector>

namespace softlab::neighbors {

// The axis the cell numbering runs slowest along: cells are numbered x fastest, then z, then y
// (CellList::row), so a pass over the cell-sorted points walks them from low y to high y. y is
// the scenes' up axis, the one bodies are most often built around (a generated sphere's poles).
inline constexpr int kSlowestCellAxis = 1;

template <class Real>
class CellList {
 public:
  // Sorts `pts` into cells of the given edge per axis, counted from `origin`. Throws when the
  // grid would need more than `max_cells` cells.
  void build(std::span<const Vec3<Real>> pts, const Vec3d& origin, const Vec3d& cell, std::size_t max_cells);

  // Every point's neighbours within `radius`, stencil reach k per axis; CSR in caller's order.
  // `pinned`: each thread fills and copies one contiguous share of the lists (OrderedCsrBuilder),
  // which pays when the caller's order runs the way the cell order does (a body's stored points,
  // solver/mesh/point_order.hpp) and the work is even; otherwise the fill is balanced.
  void query_all(Real radius, const std::array<int, 3>& reach, Csr& out, bool pinned = false) const;

  // Pairs i < j within `threshold`, sorted; same stencil.
  void query_pairs(Real threshold, const std::array<int, 3>& reach, std::vector<PointPair>& out) const;

  // The indexed points within `radius` of each outside point, ascending; CSR in query order. The
  // reach is in cells and may be any size (a huge radius): the stencil is found in double.
  void query_points(std::span<const Vec3<Real>> queries, Real radius, const std::array<double, 3>& reach,
                    Csr& out) const;

  [[nodiscard]] std::size_t memory_bytes() const;
  [[nodiscard]] const std::array<std::int64_t, 3>& dims() const { return dims_; }
  [[nodiscard]] std::size_t cells() const { return cell_start_.empty() ? 0 : cell_start_.size() - 1; }
  [[nodiscard]] std::size_t occupied_cells() const { return occupied_; }

 private:
  template <class Emit>
  void scan_block(std::size_t lo, std::size_t hi, Real radius, const std::array<int, 3>& reach, Emit&& emit) const;

  // The first cell of the row of cells along x at (y, z): cells are numbered x fastest, y slowest.
  [[nodiscard]] std::int64_t row(std::int64_t y, std::int64_t z) const { return (y * dims_[2] + z) * dims_[0]; }

  std::array<std::int64_t, 3> dims_{1, 1, 1};
  Vec3d origin_ = Vec3d::Zero(), inv_cell_ = Vec3d::Ones();
  std::vector<Index> cell_start_;   // cells + 1 entries
  std::vector<Index> cell_of_;      // cell of each sorted point
  std::vector<Real> xs_, ys_, zs_;  // sorted positions
  std::vector<Index> ids_;          // sorted position → caller's index
  std::size_t occupied_ = 0;

  // Scratch kept between calls (large buffers would otherwise be page-faulted in anew every
  // frame). This is why one object must not run two queries at once.
  std::vector<Index> cell_of_point_;  // build: each point's cell
  mutable OrderedCsrBuilder builder_;
};

}  // namespace softlab::neighbors
