// SPDX-License-Identifier: MIT
// `my_grid`: a neighbour search of the example's own, a uniform grid of cells one radius wide
// held in a hash map; each point looks at the 27 cells around its own. It answers as every
// softlab backend must: each list ascending, itself left out, ties at the radius included (the
// same squared-distance test, neighbors::distance2). MY_GRID_PLANT_BUG=1 drops one pair, to
// show that the comparison against brute force catches it.
#pragma once

#include <neighbors/neighbor_search.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <unordered_map>
#include <vector>

template <class Real>
class MyGrid final : public softlab::neighbors::NeighborSearch<Real> {
 public:
  [[nodiscard]] std::string_view name() const override { return "my_grid"; }
  [[nodiscard]] std::size_t memory_bytes() const override { return cells_.size() * 64; }

 protected:
  using Key = std::array<long long, 3>;
  struct KeyHash {
    std::size_t operator()(const Key& k) const {
      return static_cast<std::size_t>(k[0] * 73856093LL ^ k[1] * 19349663LL ^ k[2] * 83492791LL);
    }
  };

  Key key_of(const softlab::Vec3<Real>& p) const {
    return {static_cast<long long>(std::floor(p.x() / this->radius_)),
            static_cast<long long>(std::floor(p.y() / this->radius_)),
            static_cast<long long>(std::floor(p.z() / this->radius_))};
  }

  void do_build() override {
    cells_.clear();
    for (std::size_t i = 0; i < this->points_.size(); ++i)
      cells_[key_of(this->points_[i])].push_back(static_cast<softlab::Index>(i));
  }

  void do_query_all(softlab::Csr& out) const override {
    const Real r2 = this->radius_ * this->radius_;
    bool plant_bug = std::getenv("MY_GRID_PLANT_BUG") != nullptr;
    out.offsets.assign(1, 0);
    out.items.clear();
    std::vector<softlab::Index> list;
    for (std::size_t i = 0; i < this->points_.size(); ++i) {
      list.clear();
      const Key k = key_of(this->points_[i]);
      for (long long dx = -1; dx <= 1; ++dx)
        for (long long dy = -1; dy <= 1; ++dy)
          for (long long dz = -1; dz <= 1; ++dz) {
            const auto cell = cells_.find({k[0] + dx, k[1] + dy, k[2] + dz});
            if (cell == cells_.end()) continue;
            for (softlab::Index j : cell->second)
              if (j != i && softlab::neighbors::distance2(this->points_[i], this->points_[j]) <= r2) list.push_back(j);
          }
      std::sort(list.begin(), list.end());
      if (plant_bug && !list.empty()) {  // one missed pair
        list.pop_back();
        plant_bug = false;
      }
      out.items.insert(out.items.end(), list.begin(), list.end());
      out.offsets.push_back(static_cast<softlab::Index>(out.items.size()));
    }
  }

 private:
  std::unordered_map<Key, std::vector<softlab::Index>, KeyHash> cells_;
};
