// SPDX-License-Identifier: MIT
// The exactness check every neighbour search meets, for a project's own suites as for softlab's:
// a backend's lists, pairs and outside-point lists equal brute force's, entry for entry, in the
// precision asked for. Used inside GoogleTest tests (they ASSERT); harness/backend_suite.cpp runs
// them over every backend of the table on random, clustered, degenerate and extreme inputs.
#pragma once

#include "neighbors/brute.hpp"
#include "neighbors/neighbor_search.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string_view>
#include <vector>

namespace softlab::harness {

using neighbors::BackendOptions;
using neighbors::BruteForce;
using neighbors::distance2;
using neighbors::make_neighbor_search;
using neighbors::NeighborSearch;
using neighbors::PointPair;

template <class Real>
[[nodiscard]] std::vector<Vec3<Real>> cast(const std::vector<Vec3d>& pts) {
  std::vector<Vec3<Real>> out(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) out[i] = pts[i].cast<Real>();
  return out;
}

// n points uniform in the cube [0, side)³ moved by offset, from a seeded generator.
[[nodiscard]] inline std::vector<Vec3d> uniform(std::size_t n, double side, unsigned seed,
                                                const Vec3d& offset = Vec3d::Zero()) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, side);
  std::vector<Vec3d> p(n);
  for (auto& x : p) x = offset + Vec3d(u(rng), u(rng), u(rng));
  return p;
}

template <class Real>
[[nodiscard]] Csr brute_lists(const std::vector<Vec3<Real>>& pts, Real radius) {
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

// `backend` built on `input` at `radius` answers as brute force: the lists (ascending, no self),
// the pairs at the radius and at 0.6 of it, and the lists of outside points.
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
      ASSERT_NE(row[k], i) << backend << ": self listed";
      if (k > 0) {
        ASSERT_LT(row[k - 1], row[k]) << backend << ": not strictly ascending";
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

// Both precisions.
inline void expect_all(std::string_view backend, const std::vector<Vec3d>& pts, double radius,
                       const BackendOptions& options = {}) {
  expect_same_as_brute<double>(backend, pts, radius, options);
  expect_same_as_brute<float>(backend, pts, radius, options);
}

}  // namespace softlab::harness
