// SPDX-License-Identifier: MIT
// Every backend answers exactly like `brute`, list for list, on random, clustered, degenerate
// and extreme inputs, in float and in double.
#include "neighbors/brute.hpp"
#include "neighbors/dynamic_grid.hpp"
#include "neighbors/neighbor_search.hpp"
#include "neighbors/spatial_hash.hpp"
#include "solver/mesh/generators.hpp"
#include "test_util.hpp"

#include "run/thread_limit.hpp"

#include <algorithm>
#include <random>
#include <set>

namespace softlab::neighbors {
namespace {

template <class Real>
std::vector<Vec3<Real>> cast(const std::vector<Vec3d>& pts) {
  std::vector<Vec3<Real>> out(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) out[i] = pts[i].cast<Real>();
  return out;
}

std::vector<Vec3d> uniform(std::size_t n, double side, unsigned seed, const Vec3d& offset = Vec3d::Zero()) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, side);
  std::vector<Vec3d> p(n);
  for (auto& x : p) x = offset + Vec3d(u(rng), u(rng), u(rng));
  return p;
}

template <class Real>
Csr brute_lists(const std::vector<Vec3<Real>>& pts, Real radius) {
  BruteForce<Real> brute;
  brute.build(pts, radius);
  Csr out;
  brute.query_all(out);
  return out;
}

// Outside points near the indexed ones (moved by a fraction of the radius, or exactly on them),
// just beyond their box on every side, and far away: query_points against a brute-force loop.
template <class Real>
void expect_points_query_as_brute(const NeighborSearch<Real>& search, const std::vector<Vec3<Real>>& pts, Real r) {
  std::vector<Vec3<Real>> queries;
  const std::size_t n = pts.size();
  for (std::size_t k = 0; k < std::min<std::size_t>(n, 200); ++k) {
    const Vec3<Real>& p = pts[k * n / std::min<std::size_t>(n, 200)];
    const double a = static_cast<double>(k);
    queries.push_back(p);
    queries.push_back(p + (r * Vec3d(0.7 * std::sin(a), 0.5 * std::cos(a), -0.4).cast<Real>()));
  }
  Vec3<Real> lo = Vec3<Real>::Zero(), hi = Vec3<Real>::Zero();
  if (n) lo = hi = pts[0];
  for (const auto& p : pts) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  queries.push_back(hi + Vec3<Real>::Constant(Real(0.9) * r));
  queries.push_back(lo - Vec3<Real>::Constant(Real(0.9) * r));
  queries.push_back(lo - Vec3<Real>::Constant(Real(1e6) * r));
  queries.push_back(hi + Vec3<Real>(Real(3) * r, Real(0), Real(0)));
  Csr got;
  search.query_points(queries, got);
  ASSERT_EQ(got.rows(), queries.size()) << search.name();
  const Real r2 = r * r;
  for (std::size_t q = 0; q < queries.size(); ++q) {
    std::vector<Index> want;
    for (std::size_t j = 0; j < n; ++j)
      if (distance2(queries[q], pts[j]) <= r2) want.push_back(static_cast<Index>(j));
    const auto row = got.row(q);
    ASSERT_EQ(std::vector<Index>(row.begin(), row.end()), want)
        << search.name() << " (" << sizeof(Real) * 8 << "-bit), outside point " << q;
  }
}

template <class Real>
void expect_same_as_brute(std::string_view backend, const std::vector<Vec3d>& input, double radius,
                          const BackendOptions& options = {}) {
  const std::vector<Vec3<Real>> pts = cast<Real>(input);
  const Csr expected = brute_lists<Real>(pts, static_cast<Real>(radius));
  auto search = make_neighbor_search<Real>(backend, options);
  search->build(pts, static_cast<Real>(radius));
  Csr got;
  search->query_all(got);
  ASSERT_EQ(got.offsets, expected.offsets) << backend << " (" << sizeof(Real) * 8 << "-bit)";
  ASSERT_EQ(got.items, expected.items) << backend << " (" << sizeof(Real) * 8 << "-bit)";
  for (std::size_t i = 0; i < got.rows(); ++i) {
    const auto row = got.row(i);
    for (std::size_t k = 0; k < row.size(); ++k) {
      ASSERT_NE(row[k], i) << "self listed";
      if (k > 0) {
        ASSERT_LT(row[k - 1], row[k]) << "not strictly ascending";
      }
    }
  }
  // The pair query at the build radius and at a smaller threshold.
  for (double t : {radius, 0.6 * radius}) {
    std::vector<PointPair> pairs, want;
    search->query_pairs(static_cast<Real>(t), pairs);
    const Real t2 = static_cast<Real>(t) * static_cast<Real>(t);
    for (std::size_t i = 0; i < expected.rows(); ++i)
      for (Index j : expected.row(i))
        if (j > i && distance2(pts[i], pts[j]) <= t2) want.push_back({static_cast<Index>(i), j});
    ASSERT_EQ(pairs, want) << backend << " pairs at " << t;
  }
  expect_points_query_as_brute<Real>(*search, pts, static_cast<Real>(radius));
}

void expect_all(std::string_view backend, const std::vector<Vec3d>& pts, double radius,
                const BackendOptions& options = {}) {
  expect_same_as_brute<double>(backend, pts, radius, options);
  expect_same_as_brute<float>(backend, pts, radius, options);
}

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
  test::expect_input_error([&] { s->build(pts, 0.0); }, {std::string(GetParam()), "radius"});
  test::expect_input_error([&] { s->build(pts, -1.0); }, {"radius"});
  test::expect_input_error([&] { s->build(pts, std::numeric_limits<double>::quiet_NaN()); }, {"radius"});
  std::vector<Vec3d> bad = pts;
  bad[4].y() = std::numeric_limits<double>::quiet_NaN();
  test::expect_input_error([&] { s->build(bad, 0.1); }, {"point 4", "non-finite"});
  s->build(pts, 0.1);
  std::vector<PointPair> pairs;
  test::expect_input_error([&] { s->query_pairs(0.2, pairs); }, {"threshold"});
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
    test::expect_input_error([&] { s->build(pts, 0.06); }, {std::string(GetParam()), "point 9001 ", "non-finite"});
  }
  pts[9001].z() = 0.5;
  pts[15000].x() = 0.5;
  auto s = make_neighbor_search<double>(GetParam());
  test::expect_input_error([&] { s->build(pts, 0.06); }, {"point 19999 ", "non-finite"});  // the last point too
}

TEST_P(Backend, NonFiniteOutsidePointsAreRefused) {
  auto s = make_neighbor_search<double>(GetParam());
  const std::vector<Vec3d> pts = uniform(50, 1.0, 16);
  s->build(pts, 0.2);
  std::vector<Vec3d> queries(3, Vec3d(0.5, 0.5, 0.5));
  queries[2].z() = std::numeric_limits<double>::infinity();
  Csr out;
  test::expect_input_error([&] { s->query_points(queries, out); },
                           {std::string(GetParam()), "query point 2", "non-finite"});
}

// Every backend of the table, by name: a backend added to neighbors/backends.cpp is tested here.
std::vector<std::string_view> backend_names() {
  std::vector<std::string_view> names;
  for (const BackendInfo& b : backends()) names.push_back(b.name);
  return names;
}

INSTANTIATE_TEST_SUITE_P(All, Backend, ::testing::ValuesIn(backend_names()),
                         [](const ::testing::TestParamInfo<std::string_view>& p) { return std::string(p.param); });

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
