// SPDX-License-Identifier: MIT
// The answer-size estimate a search checks before it builds an answer (NeighborSearch::
// estimated_entries): it must not depend on how the points are numbered.
#include "neighbors/neighbor_search.hpp"
#include "test_util.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

namespace softlab::neighbors {
namespace {

TEST(HugeAnswers, TheEstimateDoesNotDependOnHowThePointsAreNumbered) {
  // 200,000 points on a unit sphere numbered from pole to pole (a Fibonacci lattice: the order
  // bodies are stored in is as spatial), about 30 neighbours each. A sample taken by stride
  // followed the numbering and counted each query point itself: it said 3.2 times the answer
  // (2.6 times when shuffled).
  const std::size_t n = 200000;
  const double golden_angle = std::numbers::pi * (3.0 - std::sqrt(5.0));
  std::vector<Vec3d> pts(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double y = 1.0 - 2.0 * (static_cast<double>(i) + 0.5) / static_cast<double>(n);
    const double r = std::sqrt(1.0 - y * y), th = golden_angle * static_cast<double>(i);
    pts[i] = Vec3d(r * std::cos(th), y, r * std::sin(th));
  }
  for (bool shuffled : {false, true}) {
    if (shuffled) std::shuffle(pts.begin(), pts.end(), std::mt19937(5));
    auto s = make_neighbor_search<double>("grid");
    s->build(pts, std::sqrt(4.0 * 30.0 / static_cast<double>(n)));
    Csr out;
    s->query_all(out);
    const double truth = static_cast<double>(out.items.size());
    EXPECT_GT(truth, 25.0 * n);
    EXPECT_LT(s->estimated_entries(), 1.5 * truth) << (shuffled ? "shuffled" : "pole to pole");
    EXPECT_GT(s->estimated_entries(), truth / 1.5) << (shuffled ? "shuffled" : "pole to pole");
  }
}

}  // namespace
}  // namespace softlab::neighbors
