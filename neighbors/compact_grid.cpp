// SPDX-License-Identifier: MIT
#include "neighbors/compact_grid.hpp"

#include <cmath>

namespace softlab::neighbors {

template <class Real>
void CompactGrid<Real>::do_build() {
  const auto pts = this->points_;
  const std::size_t n = pts.size();
  const Box<Real> box = n ? bounds_of(pts) : Box<Real>{Vec3<Real>::Zero(), Vec3<Real>::Zero()};
  double cell = safe_cell_size(this->radius_, box);
  const Vec3d extent = (box.hi - box.lo).template cast<double>();
  const auto cells_for = [&](double c) {
    double total = 1;
    for (int a = 0; a < 3; ++a) total *= std::floor(extent[a] / c) + 1;
    return total;
  };
  const double limit = 8.0 * static_cast<double>(n) + 4096.0;
  while (cells_for(cell) > limit) cell *= 1.25;  // sparse domain: coarser cells, still exact
  cells_.build(pts, box.lo.template cast<double>(), Vec3d::Constant(cell), static_cast<std::size_t>(limit) + 1);
}

template class CompactGrid<float>;
template class CompactGrid<double>;

}  // namespace softlab::neighbors
