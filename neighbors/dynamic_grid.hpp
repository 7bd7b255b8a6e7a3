// SPDX-License-Identifier: MIT
// `dynamic_grid` — the seed's collision grid (4.3, eqs. 4.5–4.8): one axis-aligned box over all
// points (bodies and environment) rebuilt every frame, NP = ∛Nn cells per axis so that a cell
// holds about one point, cell edge = extent / NP per axis. Pairs closer than a threshold are
// found by scanning the cells within reach k = ⌈threshold / cell⌉ on each axis (the seed's 27
// when the cells are at least the threshold). A fixed cell edge can be set instead of ∛Nn, for
// the seed's Table 4-1 sweep. Its lists are filled by work stealing, not in pinned shares: its
// points come body after body and its work gathers where bodies touch (pinned, the 2,048 space
// blobs' contacts took 6 % longer on 2 threads).
#pragma once

#include "neighbors/cell_list.hpp"

namespace softlab::neighbors {

template <class Real>
class DynamicGrid final : public NeighborSearch<Real> {
 public:
  explicit DynamicGrid(const BackendOptions& options = {}) : fixed_cell_(options.dynamic_cell_size) {}
  [[nodiscard]] std::string_view name() const override { return "dynamic_grid"; }
  [[nodiscard]] std::size_t memory_bytes() const override { return cells_.memory_bytes(); }
  [[nodiscard]] const CellList<Real>& cells() const { return cells_; }
  [[nodiscard]] const Vec3d& cell_size() const { return cell_; }

 protected:
  void do_build() override;
  void do_query_all(Csr& out) const override { cells_.query_all(this->radius_, reach(this->radius_), out); }
  void do_query_pairs(Real threshold, std::vector<PointPair>& out) const override {
    cells_.query_pairs(threshold, reach(threshold), out);
  }
  void do_query_points(std::span<const Vec3<Real>> queries, Csr& out) const override {
    cells_.query_points(queries, this->radius_, reach_cells(this->radius_), out);
  }

 private:
  // The cells a threshold spans per axis (any size), and the same clamped to the grid: a reach
  // past its edge scans no more cells than one to it (all the points' own queries need).
  [[nodiscard]] std::array<double, 3> reach_cells(Real threshold) const;
  [[nodiscard]] std::array<int, 3> reach(Real threshold) const;

  double fixed_cell_;
  Vec3d cell_ = Vec3d::Ones();
  double margin_ = 0;
  CellList<Real> cells_;
};

}  // namespace softlab::neighbors
