// SPDX-License-Identifier: MIT
#include "neighbors/dynamic_grid.hpp"

#include <algorithm>
#include <cmath>

namespace softlab::neighbors {

template <class Real>
void DynamicGrid<Real>::do_build() {
  const auto pts = this->points_;
  const std::size_t n = pts.size();
  const Box<Real> box = n ? bounds_of(pts) : Box<Real>{Vec3<Real>::Zero(), Vec3<Real>::Zero()};
  const Vec3d extent = (box.hi - box.lo).template cast<double>();
  // NP = ∛Nn cells per axis (4.5), cell = extent / NP (4.6–4.8).
  const double np = std::max(1.0, std::floor(std::cbrt(static_cast<double>(n))));
  // A flat axis (all points in one plane) still needs a positive cell edge.
  const double floor_edge = std::max(extent.maxCoeff() / np, safe_cell_size(this->radius_, box));
  for (int a = 0; a < 3; ++a) {
    cell_[a] = fixed_cell_ > 0 ? fixed_cell_ : extent[a] / np;
    if (!(cell_[a] > 0)) cell_[a] = floor_edge;
  }
  // How much the rounded radius test can exceed the radius, in coordinates (safe_cell_size).
  margin_ = safe_cell_size(this->radius_, box) - static_cast<double>(this->radius_);
  const double cells = (std::floor(extent[0] / cell_[0]) + 1) * (std::floor(extent[1] / cell_[1]) + 1) *
                       (std::floor(extent[2] / cell_[2]) + 1);
  const double limit = std::max(64.0 * static_cast<double>(n), 1048576.0);
  if (cells > limit)
    throw InputError("dynamic_grid: a cell edge of " + std::to_string(cell_.minCoeff()) + " over this extent needs " +
                     std::to_string(cells) + " cells; use larger cells");
  cells_.build(pts, box.lo.template cast<double>(), cell_, static_cast<std::size_t>(limit) + 1);
}

template <class Real>
std::array<double, 3> DynamicGrid<Real>::reach_cells(Real threshold) const {
  std::array<double, 3> k{};
  for (int a = 0; a < 3; ++a) k[a] = std::ceil((static_cast<double>(threshold) + margin_) / cell_[a]);
  return k;
}

template <class Real>
std::array<int, 3> DynamicGrid<Real>::reach(Real threshold) const {
  // Clamped in double, before the cast: a radius of 10^9 over cells of 10^-2 is every cell, not
  // an overflow of int to no cell at all.
  const std::array<double, 3> cells = reach_cells(threshold);
  std::array<int, 3> k{};
  for (int a = 0; a < 3; ++a) k[a] = static_cast<int>(std::min(cells[a], static_cast<double>(cells_.dims()[a])));
  return k;
}

template class DynamicGrid<float>;
template class DynamicGrid<double>;

}  // namespace softlab::neighbors
