// SPDX-License-Identifier: MIT
// The stored point order (solver/mesh/point_order.hpp): reverse Cuthill–McKee is a permutation
// that brings every spring's ends near each other, the renumbered mesh is the same surface, and
// a body built from a mesh keeps the mesh's own numbering for what the user sees.
#include "solver/mesh/point_order.hpp"
#include "core/errors.hpp"
#include "neighbors/cell_list.hpp"
#include "solver/mesh/generators.hpp"
#include "solver/model/soft_body.hpp"
#include "solver/scene/library.hpp"
#include "solver/world/world.hpp"
#include "test_util.hpp"

#include <algorithm>
#include <numeric>
#include <set>

namespace softlab {
namespace {

bool is_permutation_of_n(std::vector<Index> order) {
  std::sort(order.begin(), order.end());
  for (std::size_t k = 0; k < order.size(); ++k)
    if (order[k] != k) return false;
  return true;
}

TEST(PointOrder, ReverseCuthillMcKeeBringsEverySpringsEndsTogether) {
  // An icosphere numbers its points level by level; at 40,962 points a spring's ends lie up to
  // the whole body apart. A breadth-first front on a sphere is a ring of at most a few hundred.
  const Mesh m = icosphere(6, 1.0);
  const MeshTopology before = build_topology(m);
  const std::vector<Index> order = reverse_cuthill_mckee(before, m.points);
  ASSERT_EQ(order.size(), m.points.size());
  EXPECT_TRUE(is_permutation_of_n(order));
  const Renumbered r = renumber(m, order);
  const MeshTopology after = build_topology(r.mesh);
  EXPECT_GT(spring_bandwidth(before), m.points.size() / 2);
  EXPECT_LT(spring_bandwidth(after), m.points.size() / 50);
  EXPECT_EQ(after.edges.size(), before.edges.size());
  EXPECT_TRUE(after.closed());
  EXPECT_TRUE(after.consistent_winding);
  EXPECT_NEAR(signed_volume(r.mesh), signed_volume(m), 1e-12 * signed_volume(m));  // same surface, same winding
}

// The numbering starts at the highest point along the search's slowest cell axis and, reversed,
// runs up that axis as the cell order does: the first half of the points is the lower half.
TEST(PointOrder, TheNumberingRunsUpTheSlowestCellAxis) {
  constexpr int axis = neighbors::kSlowestCellAxis;
  for (const Mesh& m : {icosphere(5, 1.0), uv_sphere(32, 63, 0.5)}) {
    const std::vector<Index> order = reverse_cuthill_mckee(build_topology(m), m.points);
    const std::size_t n = order.size();
    Index top = 0;
    for (Index i = 0; i < n; ++i)
      if (m.points[i][axis] > m.points[top][axis]) top = i;
    EXPECT_EQ(order.back(), top);  // the start, numbered last
    std::vector<double> height(n);
    for (std::size_t k = 0; k < n; ++k) height[k] = m.points[order[k]][axis];
    std::vector<double> sorted = height;
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(n / 2), sorted.end());
    const double median = sorted[n / 2];
    std::size_t lower = 0;
    for (std::size_t k = 0; k < n / 2; ++k) lower += height[k] <= median;
    EXPECT_GE(static_cast<double>(lower), 0.95 * static_cast<double>(n / 2)) << n << " points";
  }
}

TEST(PointOrder, RenumberedMeshIsTheSameSurfaceWithTrianglesByLowestCorner) {
  const Mesh m = uv_sphere(12, 9, 0.5);
  const Renumbered r = renumber(m, reverse_cuthill_mckee(build_topology(m), m.points));
  ASSERT_EQ(r.mesh.points.size(), m.points.size());
  for (std::size_t k = 0; k < m.points.size(); ++k) EXPECT_EQ(r.mesh.points[k], m.points[r.point_from[k]]);
  ASSERT_EQ(r.mesh.triangles.size(), m.triangles.size());
  EXPECT_TRUE(is_permutation_of_n(r.triangle_from));
  Index last_lowest = 0;
  for (std::size_t t = 0; t < r.mesh.triangles.size(); ++t) {
    const Triangle& now = r.mesh.triangles[t];
    const Triangle& was = m.triangles[r.triangle_from[t]];
    for (int c = 0; c < 3; ++c) EXPECT_EQ(r.point_from[now[c]], was[c]);  // same corners, same order
    const Index lowest = std::min({now[0], now[1], now[2]});
    EXPECT_GE(lowest, last_lowest);
    last_lowest = lowest;
  }
}

TEST(PointOrder, SeparatePartsAndLonePointsAreEachNumberedOnce) {
  // Two spheres side by side and a point no spring reaches.
  Mesh m = icosphere(2, 0.5);
  const Mesh other = icosphere(1, 0.5);
  const auto base = static_cast<Index>(m.points.size());
  for (const Vec3d& p : other.points) m.points.push_back(p + Vec3d(2, 0, 0));
  for (const Triangle& t : other.triangles) m.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  m.points.push_back(Vec3d(9, 9, 9));
  const MeshTopology topo = build_topology(m);
  const std::vector<Index> order = reverse_cuthill_mckee(topo, m.points);
  EXPECT_TRUE(is_permutation_of_n(order));
  // Each part is contiguous in the new order.
  std::vector<int> part_of(order.size());
  for (std::size_t k = 0; k < order.size(); ++k)
    part_of[k] = order[k] < base ? 0 : order[k] + 1 == m.points.size() ? 2 : 1;
  int changes = 0;
  for (std::size_t k = 1; k < order.size(); ++k) changes += part_of[k] != part_of[k - 1];
  EXPECT_EQ(changes, 2);
  EXPECT_THROW((void)renumber(m, std::vector<Index>(m.points.size(), 0)), InternalError);
}

TEST(PointOrder, ABodyIsStoredRenumberedAndShowsTheMeshsNumbering) {
  const Mesh m = icosphere(3, 0.5);
  const SoftBody<double> b = make_soft_body<double>(springs_only(10, 0.1, 1), m, "grid");
  ASSERT_EQ(b.size(), m.points.size());
  std::size_t moved = 0;
  for (std::size_t i = 0; i < b.size(); ++i) {
    EXPECT_EQ(b.x[i], m.points[b.user_point(i)]);
    moved += b.user_point(i) != i;
  }
  EXPECT_GT(moved, b.size() / 2);
  EXPECT_LT(spring_bandwidth(b.topology()), spring_bandwidth(build_topology(m)) / 10);
  EXPECT_EQ(b.in_user_order(b.x), m.points);
  EXPECT_EQ(b.user_triangles(), m.triangles);
}

TEST(PointOrder, ABlowUpNamesThePointByTheMeshsNumber) {
  Scene s = icosphere_scene(3, 0.5, springs_only(10, 0, 1));  // undamped: the kick stays on its point
  World<double> w(s);
  SoftBody<double>& b = w.bodies()[0];
  std::size_t stored = 0;  // the stored point that is the mesh's point 100
  while (b.user_point(stored) != 100) ++stored;
  ASSERT_NE(stored, 100u);
  b.v[stored] = Vec3d(1e6, 0, 0);
  try {
    w.step();
    FAIL() << "no blow-up";
  } catch (const SimulationError& e) {
    EXPECT_NE(std::string(e.what()).find("point 100: speed"), std::string::npos) << e.what();
  }
}

TEST(PointOrder, AnOpenSheetIsRenumberedToo) {
  Scene s = load_scene("cloth");
  const SoftBody<double> b = make_soft_body<double>(s.bodies[0], s.backend);
  std::size_t moved = 0;
  for (std::size_t i = 0; i < b.size(); ++i) moved += b.user_point(i) != i;
  EXPECT_GT(moved, 0u);
  const Mesh m = build_mesh(s.bodies[0].mesh, s.bodies[0].scale, s.bodies[0].translate);
  EXPECT_EQ(b.user_triangles(), m.triangles);
}

}  // namespace
}  // namespace softlab
