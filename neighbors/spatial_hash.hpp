// SPDX-License-Identifier: MIT
// `hash` — the seed's partitioning and hashing scheme (4.1–4.4). Space is cut into cells of
// edge 2h; cell (cx, cy, cz) goes to bucket (cx mod HT, cy mod HT, cz mod HT) of an HT³ table;
// a query tests every point in the buckets of its own and its 26 neighbouring cells.
//
// Unlike the seed's Fig. 4-12 lists: buckets have no fixed capacity (the seed's hold 100),
// the modulus is taken non-negative (C++ % is negative for negative cells), and when
// neighbouring cells wrap onto the same bucket (HT < 3, or cells HT apart) the bucket is
// visited once, so no point is reported twice. Points of other cells that share a bucket are
// rejected by the distance test, so the answer is exact for any HT.
#pragma once

#include "neighbors/neighbor_search.hpp"

namespace softlab::neighbors {

template <class Real>
class SpatialHash final : public NeighborSearch<Real> {
 public:
  explicit SpatialHash(const BackendOptions& options = {}) : requested_ht_(options.hash_table_size) {}
  [[nodiscard]] std::string_view name() const override { return "hash"; }
  [[nodiscard]] std::size_t memory_bytes() const override;
  [[nodiscard]] std::int64_t table_size() const { return ht_; }

 protected:
  void do_build() override;
  void do_query_all(Csr& out) const override;

 private:
  [[nodiscard]] std::int64_t bucket(std::int64_t cx, std::int64_t cy, std::int64_t cz) const;

  int requested_ht_;
  std::int64_t ht_ = 1;
  double inv_cell_ = 1;
  Vec3d origin_ = Vec3d::Zero();
  Csr buckets_;                                     // bucket → point indices, ascending
  std::vector<Vec3<Real>> sorted_;                  // positions in bucket order
  std::vector<std::array<std::int64_t, 3>> cells_;  // cell of each point
};

}  // namespace softlab::neighbors
