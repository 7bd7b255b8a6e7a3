// SPDX-License-Identifier: MIT
// Every neighbour-search backend of softlab's table on random points, list for list against
// brute force. Prints one line per backend; exits 1 when any list differs.
#include <neighbors/neighbor_search.hpp>

#include <cstdio>
#include <random>
#include <vector>

int main() {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<softlab::Vec3d> points(3000);
  for (auto& p : points) p = {u(rng), u(rng), u(rng)};
  const double radius = 0.12;

  softlab::Csr reference;
  auto brute = softlab::neighbors::make_neighbor_search<double>("brute");
  brute->build(points, radius);
  brute->query_all(reference);

  int failures = 0;
  for (const softlab::neighbors::BackendInfo& backend : softlab::neighbors::backends()) {
    auto search = backend.make<double>({});
    search->build(points, radius);
    softlab::Csr lists;
    search->query_all(lists);
    const bool same = lists.offsets == reference.offsets && lists.items == reference.items;
    std::printf("%-14s %zu entries %s\n", std::string(backend.name).c_str(), lists.items.size(),
                same ? "same as brute" : "DIFFERENT");
    failures += same ? 0 : 1;
  }
  return failures == 0 ? 0 : 1;
}
