// SPDX-License-Identifier: MIT
// Every backend in the table answers exactly like `brute`, list for list, on random, clustered,
// degenerate and extreme inputs, in float and in double; 1 and 2 threads give the same lists;
// bad arguments and non-finite points are refused by name. The suite is instantiated over the
// table when the tests start (InitGoogleTest), so it sees the backends a program registers.
#include "harness/exactness.hpp"
#include "harness/expect.hpp"
#include "harness/suites.hpp"
#include "harness/table_params.hpp"
#include "run/thread_limit.hpp"
#include "solver/mesh/generators.hpp"

#include <limits>

namespace softlab::harness {

using neighbors::backends;

namespace {

class Backend : public ::testing::TestWithParam<std::string_view> {};

TEST_P(Backend, UniformRandomPoints) {
  // 3,000 points in a unit cube, about 30 neighbours each.
  expect_all(GetParam(), uniform(3000, 1.0, 1), 0.134);
  expect_all(GetParam(), uniform(500, 1.0, 2), 0.05);  // few neighbours
}

TEST_P(Backend, SphereSurface) {
  expect_all(GetParam(), uv_sphere(32, 63, 0.5).points, 0.08);
  expect_all(GetParam(), icosphere(3, 1.0).points, 0.2);
}

TEST_P(Backend, ClusteredPoints) {
  std::vector<Vec3d> pts;
  for (int c = 0; c < 5; ++c) {
    auto blob = uniform(300, 0.05, 10 + c, Vec3d(c * 0.3, 0.1 * c, -0.2 * c));
    pts.insert(pts.end(), blob.begin(), blob.end());
  }
  expect_all(GetParam(), pts, 0.03);
}

TEST_P(Backend, EveryPointInOneCell) { expect_all(GetParam(), uniform(400, 0.01, 3), 0.5); }

TEST_P(Backend, PointsOnALine) {
  std::vector<Vec3d> pts;
  for (int i = 0; i < 500; ++i) pts.push_back(Vec3d(0.01 * i, 0.0, 0.0));
  expect_all(GetParam(), pts, 0.035);
  std::vector<Vec3d> diagonal;
  for (int i = 0; i < 300; ++i) diagonal.push_back(Vec3d(1, 2, 3) * (0.01 * i));
  expect_all(GetParam(), diagonal, 0.1);
}

TEST_P(Backend, CoincidentPoints) {
  std::vector<Vec3d> pts;
  for (int copy = 0; copy < 60; ++copy)
    for (int k = 0; k < 5; ++k) pts.push_back(Vec3d(k * 0.25, 0.0, 0.5));
  expect_all(GetParam(), pts, 0.1);
  expect_all(GetParam(), std::vector<Vec3d>(200, Vec3d(1, 1, 1)), 0.1);
}

TEST_P(Backend, TiesAtTheRadiusAreIncluded) {
  // A lattice of spacing 0.25 (exact in binary) with radius 0.25: every axis neighbour is a tie.
  std::vector<Vec3d> pts;
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 8; ++j)
      for (int k = 0; k < 8; ++k) pts.push_back(0.25 * Vec3d(i, j, k));
  expect_all(GetParam(), pts, 0.25);
  expect_all(GetParam(), pts, 0.5);
}

TEST_P(Backend, NegativeAndVeryLargeCoordinates) {
  expect_all(GetParam(), uniform(1500, 2.0, 4, Vec3d(-3.0, -7.5, -1.0)), 0.2);
  expect_all(GetParam(), uniform(800, 1.0, 5, Vec3d(-1e4, 2e4, -5e3)), 0.15);
  expect_all(GetParam(), uniform(800, 1e6, 6, Vec3d(-5e5, -5e5, -5e5)), 1.2e5);
  expect_same_as_brute<double>(GetParam(), uniform(500, 1.0, 7, Vec3d(1e9, -1e9, 3e9)), 0.2);
}

TEST_P(Backend, ZeroAndOnePoints) {
  expect_all(GetParam(), {}, 0.1);
  expect_all(GetParam(), {Vec3d(1, 2, 3)}, 0.1);
}

TEST_P(Backend, RadiusLargerThanTheDomain) { expect_all(GetParam(), uniform(300, 1.0, 8), 5.0); }

// Radii far past the domain and the cells (dynamic_grid's reach once overflowed an int and found
// no pair at all above about 6e8): every pair, on clustered and spread points.
TEST_P(Backend, HugeRadiiFindEveryPair) {
  std::vector<Vec3d> pts = uniform(200, 1.0, 9);
  const std::vector<Vec3d> far = uniform(100, 1e3, 10, Vec3d(-5e3, 2e3, -1e3));
  pts.insert(pts.end(), far.begin(), far.end());
  for (double r : {6e8, 1e9, 1e12}) expect_all(GetParam(), pts, r);
  expect_same_as_brute<double>(GetParam(), pts, 1e30);
}

TEST_P(Backend, OneAndTwoThreadsGiveIdenticalLists) {
  // Uniform points, and three far-apart clusters in shuffled order.
  std::vector<Vec3d> clusters;
  for (const Vec3d& at : {Vec3d(0, 0, 0), Vec3d(5, 5, 5), Vec3d(-3, 2, 8)})
    for (const Vec3d& p : uniform(4000, 0.5, 12, at)) clusters.push_back(p);
  std::shuffle(clusters.begin(), clusters.end(), std::mt19937(13));
  for (const std::vector<Vec3d>& pts : {uniform(20000, 1.0, 9), clusters}) {
    Csr one, two;
    {
      const ThreadLimit limit(1);
      auto s = make_neighbor_search<double>(GetParam());
      s->build(pts, 0.06);
      s->query_all(one);
    }
    {
      const ThreadLimit limit(2);
      auto s = make_neighbor_search<double>(GetParam());
      s->build(pts, 0.06);
      s->query_all(two);
    }
    EXPECT_EQ(one.offsets, two.offsets);
    EXPECT_EQ(one.items, two.items);
    EXPECT_GT(one.items.size(), 10 * pts.size());  // about 30 neighbours a point: lists to compare
  }
}

TEST_P(Backend, BadArgumentsAreRefused) {
  auto s = make_neighbor_search<double>(GetParam());
  const std::vector<Vec3d> pts = uniform(10, 1.0, 10);
  expect_input_error([&] { s->build(pts, 0.0); }, {std::string(GetParam()), "radius"});
  expect_input_error([&] { s->build(pts, -1.0); }, {"radius"});
  expect_input_error([&] { s->build(pts, std::numeric_limits<double>::quiet_NaN()); }, {"radius"});
  std::vector<Vec3d> bad = pts;
  bad[4].y() = std::numeric_limits<double>::quiet_NaN();
  expect_input_error([&] { s->build(bad, 0.1); }, {"point 4", "non-finite"});
  s->build(pts, 0.1);
  std::vector<PointPair> pairs;
  expect_input_error([&] { s->query_pairs(0.2, pairs); }, {"threshold"});
  EXPECT_FALSE(s->name().empty());
  EXPECT_GE(s->memory_bytes(), 0u);
}

TEST_P(Backend, TheLowestNonFinitePointIsNamedOnOneAndTwoThreads) {
  // Enough points for the check to split them between threads, the bad ones in either share.
  std::vector<Vec3d> pts = uniform(20000, 1.0, 11);
  pts[15000].x() = std::numeric_limits<double>::infinity();
  pts[9001].z() = -std::numeric_limits<double>::infinity();
  pts[19999].y() = std::numeric_limits<double>::quiet_NaN();
  for (int threads : {1, 2}) {
    const ThreadLimit limit(threads);
    auto s = make_neighbor_search<double>(GetParam());
    expect_input_error([&] { s->build(pts, 0.06); }, {std::string(GetParam()), "point 9001 ", "non-finite"});
  }
  pts[9001].z() = 0.5;
  pts[15000].x() = 0.5;
  auto s = make_neighbor_search<double>(GetParam());
  expect_input_error([&] { s->build(pts, 0.06); }, {"point 19999 ", "non-finite"});  // the last point too
}

TEST_P(Backend, NonFiniteOutsidePointsAreRefused) {
  auto s = make_neighbor_search<double>(GetParam());
  const std::vector<Vec3d> pts = uniform(50, 1.0, 16);
  s->build(pts, 0.2);
  std::vector<Vec3d> queries(3, Vec3d(0.5, 0.5, 0.5));
  queries[2].z() = std::numeric_limits<double>::infinity();
  Csr out;
  expect_input_error([&] { s->query_points(queries, out); }, {std::string(GetParam()), "query point 2", "non-finite"});
}

// Every backend of the table, by name, read when the tests start: a backend added to
// neighbors/backends.cpp, or registered by a project's own code (RegisterBackend), is tested here.
INSTANTIATE_TEST_SUITE_P(All, Backend, ::testing::ValuesIn(entry_names(backends())), entry_param_name);

}  // namespace

void link_backend_suite() {}

}  // namespace softlab::harness
