// SPDX-License-Identifier: MIT
#include "neighbors/brute.hpp"

#include "neighbors/csr_builder.hpp"

namespace softlab::neighbors {

template <class Real>
void BruteForce<Real>::do_query_all(Csr& out) const {
  const auto pts = this->points_;
  const Real r2 = this->radius_ * this->radius_;
  build_csr_parallel(pts.size(), out, [&](std::size_t i, std::vector<Index>& list) {
    const Vec3<Real> p = pts[i];
    for (std::size_t j = 0; j < pts.size(); ++j)
      if (j != i && distance2(p, pts[j]) <= r2) list.push_back(static_cast<Index>(j));
  });
}

template class BruteForce<float>;
template class BruteForce<double>;

}  // namespace softlab::neighbors
