// SPDX-License-Identifier: MIT
// What only some backends have (the hash's table size, the dynamic grid's cube-root rule) and the
// table as a whole. The exactness suite every backend meets, against brute force, is the
// harness's (harness/backend_suite.cpp, run by harness_tests).
#include "harness/exactness.hpp"
#include "neighbors/dynamic_grid.hpp"
#include "neighbors/neighbor_search.hpp"
#include "neighbors/spatial_hash.hpp"
#include "test_util.hpp"

#include <set>

namespace softlab::neighbors {
namespace {

using harness::cast;
using harness::expect_all;
using harness::expect_same_as_brute;
using harness::uniform;

TEST(Backends, UnknownNamesAreRefusedListingTheKnownOnes) {
  test::expect_input_error([] { (void)make_neighbor_search<double>("bvh"); }, {"bvh", "brute", "grid", "kdtree"});
  std::set<std::string_view> names;
  for (const BackendInfo& b : backends()) {
    EXPECT_TRUE(names.insert(b.name).second) << b.name << " is listed twice";
    EXPECT_EQ(make_neighbor_search<float>(b.name)->name(), b.name);
    EXPECT_EQ(make_neighbor_search<double>(b.name)->name(), b.name);
    EXPECT_FALSE(b.doc.empty()) << b.name;
  }
}

TEST(SpatialHash, AnyTableSizeIsExact) {
  // HT = 1 and 2 make neighbouring cells share buckets; a prime does not divide the cell grid.
  const auto pts = uniform(1500, 1.0, 11, Vec3d(-0.5, -0.5, -0.5));
  for (int ht : {1, 2, 3, 7, 13}) {
    BackendOptions o;
    o.hash_table_size = ht;
    expect_all("hash", pts, 0.1, o);
  }
  SpatialHash<double> h;
  h.build(cast<double>(pts), 0.1);
  EXPECT_EQ(h.table_size(), 11);  // ≈ ∛1500
}

TEST(SpatialHash, BucketsHaveNoCapacityLimit) {
  // 1,000 points in one cell: the seed's 100-entry lists would drop 900.
  BackendOptions o;
  o.hash_table_size = 4;
  expect_all("hash", uniform(1000, 0.01, 12), 0.05, o);
}

TEST(DynamicGrid, TenThousandPointsInOneCell) {
  BackendOptions o;
  o.dynamic_cell_size = 10.0;
  expect_same_as_brute<double>("dynamic_grid", uniform(10000, 1.0, 13), 0.02, o);
}

TEST(DynamicGrid, UsesTheCubeRootRule) {
  DynamicGrid<double> g;
  const auto pts = cast<double>(uniform(8000, 200.0, 14));
  g.build(pts, 5.0);
  // NP = ∛8000 = 20 cells per axis, cell = extent / 20 ≈ 10.
  EXPECT_EQ(g.cells().dims()[0], 21);  // the top face of the box opens one more cell
  EXPECT_NEAR(g.cell_size().x(), 10.0, 0.05);
}

}  // namespace
}  // namespace softlab::neighbors

namespace softlab::neighbors {
namespace {

TEST(HugeAnswers, AreRefusedUpFrontWithTheEstimate) {
  // A million points inside one radius: 10¹² entries. Refused before anything large is made.
  const std::vector<Vec3<float>> pts(1000000, Vec3<float>(1, 2, 3));
  for (std::string_view backend : {"brute", "grid", "dynamic_grid"}) {
    auto s = make_neighbor_search<float>(backend);
    s->build(pts, 1.0f);
    EXPECT_GT(s->estimated_entries(), 0.9e12);
    Csr out;
    test::expect_input_error([&] { s->query_all(out); }, {std::string(backend), "neighbour entries", "smaller radius"});
    EXPECT_TRUE(out.items.empty());
    std::vector<PointPair> pairs;
    test::expect_input_error([&] { s->query_pairs(1.0f, pairs); }, {"neighbour entries"});
  }
}

TEST(HugeAnswers, OrdinaryLargeQueriesAreNotRefused) {
  const auto pts = cast<double>(uniform(200000, 1.0, 16));
  auto s = make_neighbor_search<double>("grid");
  s->build(pts, 0.02);
  EXPECT_LT(s->estimated_entries(), NeighborSearch<double>::kMaxEntries);
  Csr out;
  EXPECT_NO_THROW(s->query_all(out));
}

}  // namespace
}  // namespace softlab::neighbors
