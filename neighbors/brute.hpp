// SPDX-License-Identifier: MIT
// `brute` — the seed's AABB method: every point inside the body's bounding box, which is every
// point, is tested against every other. O(n²); the reference all other backends must match.
#pragma once

#include "neighbors/neighbor_search.hpp"

namespace softlab::neighbors {

template <class Real>
class BruteForce final : public NeighborSearch<Real> {
 public:
  explicit BruteForce(const BackendOptions& = {}) {}
  [[nodiscard]] std::string_view name() const override { return "brute"; }
  [[nodiscard]] std::size_t memory_bytes() const override { return 0; }

 protected:
  void do_build() override {}
  void do_query_all(Csr& out) const override;
};

}  // namespace softlab::neighbors
