// SPDX-License-Identifier: MIT
// `grid` — a compact cell list, the fast backend. Cells of edge h (a hair more, see
// safe_cell_size) over the points' bounding box; a counting sort by cell copies the points
// into contiguous structure-of-arrays order, so the three cells of a stencil row (x − 1, x,
// x + 1) are one contiguous run. A query point scans the 9 runs of the 27-cell stencil with the
// branch-free SIMD distance kernel, then sorts its hits by index (cell_list.hpp).
//
// Lists are produced in cell order (spatially coherent reads) and copied into the caller's
// point order at the end, each thread one contiguous share of both (pinned): this is the SPH
// search, whose points are a body's in its stored order, which runs as the cell order does. A
// domain too sparse for a dense grid (more than 8 cells per point) gets larger cells: slower,
// still exact.
#pragma once

#include "neighbors/cell_list.hpp"

namespace softlab::neighbors {

template <class Real>
class CompactGrid final : public NeighborSearch<Real> {
 public:
  explicit CompactGrid(const BackendOptions& = {}) {}
  [[nodiscard]] std::string_view name() const override { return "grid"; }
  [[nodiscard]] std::size_t memory_bytes() const override { return cells_.memory_bytes(); }
  [[nodiscard]] const CellList<Real>& cells() const { return cells_; }

 protected:
  void do_build() override;
  void do_query_all(Csr& out) const override { cells_.query_all(this->radius_, {1, 1, 1}, out, /*pinned=*/true); }
  void do_query_pairs(Real threshold, std::vector<PointPair>& out) const override {
    cells_.query_pairs(threshold, {1, 1, 1}, out);
  }
  void do_query_points(std::span<const Vec3<Real>> queries, Csr& out) const override {
    cells_.query_points(queries, this->radius_, {1, 1, 1}, out);
  }

 private:
  CellList<Real> cells_;
};

}  // namespace softlab::neighbors
