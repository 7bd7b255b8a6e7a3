// SPDX-License-Identifier: MIT
// One file, built with pkg-config alone:
//   c++ -std=c++20 pkg_config_consumer.cpp $(pkg-config --cflags --libs softlab) -o pairs
// The `grid` backend's pairs within 0.1 of a small lattice: each point has its 6 neighbours.
#include <neighbors/neighbor_search.hpp>

#include <cstdio>
#include <vector>

int main() {
  std::vector<softlab::Vec3<float>> points;
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j)
      for (int k = 0; k < 10; ++k) points.push_back({0.1f * i, 0.1f * j, 0.1f * k});
  auto search = softlab::neighbors::make_neighbor_search<float>("grid");
  search->build(points, 0.1001f);
  std::vector<softlab::neighbors::PointPair> pairs;
  search->query_pairs(0.1001f, pairs);
  std::printf("%zu pairs\n", pairs.size());  // 3 · 9 · 10 · 10 = 2,700
  return pairs.size() == 2700 ? 0 : 1;
}
