// SPDX-License-Identifier: MIT
#include "solver/mesh/mesh.hpp"
#include "solver/mesh/generators.hpp"
#include "solver/mesh/mesh_io.hpp"
#include "solver/mesh/point_order.hpp"
#include "solver/model/soft_body.hpp"
#include "test_util.hpp"

#include <cmath>
#include <numbers>
#include <random>
#include <string>

namespace softlab {
namespace {

void expect_closed_outward(const Mesh& m) {
  const MeshTopology t = build_topology(m);
  EXPECT_TRUE(t.closed());
  EXPECT_TRUE(t.consistent_winding);
  EXPECT_GT(signed_volume(m), 0.0);
  // Euler characteristic of a sphere: V − E + F = 2.
  EXPECT_EQ(
      static_cast<long>(m.points.size()) - static_cast<long>(t.edges.size()) + static_cast<long>(m.triangles.size()),
      2);
}

TEST(Generators, UvSphereHasTheSeedsCounts) {
  const Mesh m = uv_sphere(32, 63, 0.5);
  EXPECT_EQ(m.points.size(), 1986u);
  EXPECT_EQ(m.triangles.size(), 3968u);
  EXPECT_EQ(build_topology(m).edges.size(), 5952u);
  expect_closed_outward(m);
  for (const Vec3d& p : m.points) EXPECT_NEAR(p.norm(), 0.5, 1e-12);
}

TEST(Generators, IcosphereOfTwoSubdivisionsHas162Points) {
  const Mesh m = icosphere(2, 1.0);
  EXPECT_EQ(m.points.size(), 162u);
  EXPECT_EQ(m.triangles.size(), 320u);
  EXPECT_EQ(build_topology(m).edges.size(), 480u);
  expect_closed_outward(m);
  EXPECT_EQ(icosphere(0, 1.0).points.size(), 12u);
  EXPECT_EQ(icosphere(1, 1.0).points.size(), 42u);
  // Volume approaches the ball's from below as the sphere is refined.
  EXPECT_LT(signed_volume(m), 4.0 / 3.0 * std::numbers::pi);
  EXPECT_GT(signed_volume(icosphere(4, 1.0)), 0.99 * 4.0 / 3.0 * std::numbers::pi);
}

TEST(Generators, LungLobesAreClosedAndOutwardOnBothSides) {
  for (int side : {1, -1}) {
    const Mesh m = lung_lobe(24, 24, 0.1, side);
    EXPECT_EQ(m.points.size(), 2u + 24u * 23u);
    expect_closed_outward(m);
    const Aabb box = bounds(m.points);
    EXPECT_GT(box.hi.y() - box.lo.y(), 1.5 * (box.hi.x() - box.lo.x()));  // taller than wide
  }
}

TEST(Generators, FloorIsOpenAndFacesUp) {
  const Mesh m = floor_grid(4, 2.0);
  EXPECT_EQ(m.points.size(), 25u);
  EXPECT_EQ(m.triangles.size(), 32u);
  const MeshTopology t = build_topology(m);
  EXPECT_FALSE(t.closed());
  EXPECT_EQ(t.boundary_edges, 16u);
  for (const Triangle& tri : m.triangles) {
    const Vec3d n = (m.points[tri[1]] - m.points[tri[0]]).cross(m.points[tri[2]] - m.points[tri[0]]);
    EXPECT_GT(n.y(), 0.0);
  }
  ASSERT_EQ(boundary_loops(m).size(), 1u);
  EXPECT_EQ(boundary_loops(m)[0].size(), 16u);
}

// The counts the scene reader checks against the points limit before anything is built are the
// counts the generators then make.
TEST(Generators, EachKnowsHowManyPointsItMakesBeforeItMakesThem) {
  for (const GeneratorInfo& g : generators())
    for (int k : {0, 1, 3}) {
      MeshSource s;
      s.generator = std::string(g.name);
      s.segments = 5 + k;
      s.rings = 4 + 2 * k;
      s.subdivisions = k;
      s.divisions = 2 + k;
      EXPECT_EQ(g.points(s), static_cast<double>(g.build(s).points.size())) << g.name << " " << k;
    }
}

// What makes a mesh impossible to wind one way is named, not called a winding problem.
TEST(MeshFaults, DuplicatedFacesCoincidentPointsAndFlippedTrianglesAreNamed) {
  Mesh m = icosphere(1, 1.0);
  EXPECT_EQ(orientation_fault(m), "");
  Mesh dup = m;
  dup.triangles.push_back(m.triangles[5]);
  EXPECT_NE(orientation_fault(dup).find("repeats the corners of triangle 5"), std::string::npos)
      << orientation_fault(dup);
  Mesh coincident = m;
  coincident.points.push_back(m.points[3]);
  coincident.triangles[0][0] == 3 ? coincident.triangles[0][0] = 42 : coincident.triangles[0][1] = 42;
  EXPECT_NE(orientation_fault(coincident).find("points 3 and 42"), std::string::npos) << orientation_fault(coincident);
  EXPECT_NE(orientation_fault(coincident).find("not welded"), std::string::npos);
  Mesh flipped = m;
  std::swap(flipped.triangles[7][1], flipped.triangles[7][2]);
  EXPECT_NE(orientation_fault(flipped).find("both run along edge"), std::string::npos) << orientation_fault(flipped);
  EXPECT_NE(orientation_fault(flipped).find("7"), std::string::npos);
}

TEST(Generators, RefuseBadParameters) {
  test::expect_input_error([] { (void)uv_sphere(2, 10, 1.0); }, {"segments"});
  test::expect_input_error([] { (void)uv_sphere(8, 8, -1.0); }, {"radius"});
  test::expect_input_error([] { (void)icosphere(-1, 1.0); }, {"subdivisions"});
}

TEST(Topology, CsrIncidenceListsEveryEdgeAndTriangleOfAPoint) {
  const Mesh m = icosphere(1, 1.0);
  const MeshTopology t = build_topology(m);
  std::size_t edge_refs = 0, tri_refs = 0;
  for (std::size_t i = 0; i < m.points.size(); ++i) {
    for (Index e : t.point_edges.row(i)) EXPECT_TRUE(t.edges[e][0] == i || t.edges[e][1] == i);
    for (Index tri : t.point_triangles.row(i)) {
      const Triangle& tr = m.triangles[tri];
      EXPECT_TRUE(tr[0] == i || tr[1] == i || tr[2] == i);
    }
    edge_refs += t.point_edges.row_size(i);
    tri_refs += t.point_triangles.row_size(i);
  }
  EXPECT_EQ(edge_refs, 2 * t.edges.size());
  EXPECT_EQ(tri_refs, 3 * m.triangles.size());
  for (std::size_t e = 1; e < t.edges.size(); ++e) EXPECT_LT(t.edges[e - 1], t.edges[e]);
}

// The spring gather's rows (BodyTopology::spring_gather) hold each point's springs in
// point_edges' order, the second ends first: the gather subtracts and then adds, with no sign
// per item, and sums in the incidence order. On three meshes as given and as a body stores them
// (renumbered), and on springs given in any order and either direction.
TEST(Topology, TheSpringGatherRowsAreEachPointsSpringsInIncidenceOrder) {
  const auto check = [](const BodyTopology& t, const std::string& name) {
    const Csr& pe = t.mesh.point_edges;
    const Csr& rows = t.spring_gather;
    ASSERT_EQ(rows.rows(), 2 * pe.rows()) << name;
    ASSERT_EQ(rows.items.size(), pe.items.size()) << name;
    for (std::size_t i = 0; i < pe.rows(); ++i) {
      std::vector<Index> joined;
      for (int side : {1, 0})
        for (Index c : rows.row(2 * i + 1 - side)) {
          ASSERT_EQ(c % 3, 0u) << name;
          ASSERT_EQ(t.mesh.edges[c / 3][side], i) << name << " point " << i;
          joined.push_back(c / 3);
        }
      const std::span<const Index> incident = pe.row(i);
      ASSERT_EQ(joined, std::vector<Index>(incident.begin(), incident.end())) << name << " point " << i;
    }
  };
  const Mesh head = read_mesh(std::string(SOFTLAB_SOURCE_DIR) + "/data/meshes/mannequin_head_4700.obj");
  for (const auto& [name, mesh] :
       {std::pair{"uv sphere", uv_sphere(32, 63, 0.5)}, {"icosphere", icosphere(4, 0.5)}, {"open head", head}}) {
    check(*share_topology(mesh.triangles, build_topology(mesh), {}), name);
    const Mesh stored = renumber(mesh, reverse_cuthill_mckee(build_topology(mesh), mesh.points)).mesh;
    check(*share_topology(stored.triangles, build_topology(stored), {}), std::string(name) + " renumbered");
  }
  std::mt19937 rng(5);
  std::uniform_int_distribution<Index> anywhere(0, 39);
  std::vector<Edge> springs;
  while (springs.size() < 150) {
    const Edge e{anywhere(rng), anywhere(rng)};
    if (e[0] != e[1]) springs.push_back(e);
  }
  check(*share_topology({}, spring_topology(40, springs), {}), "springs in any order");
}

TEST(Topology, DetectsInconsistentWindingAndOpenMeshes) {
  Mesh m = icosphere(1, 1.0);
  std::swap(m.triangles[3][1], m.triangles[3][2]);
  EXPECT_FALSE(build_topology(m).consistent_winding);
  Mesh open = icosphere(1, 1.0);
  open.triangles.pop_back();
  const MeshTopology t = build_topology(open);
  EXPECT_FALSE(t.closed());
  EXPECT_EQ(t.boundary_edges, 3u);
  EXPECT_TRUE(t.consistent_winding);
}

TEST(Topology, RefusesOutOfRangeAndRepeatedCorners) {
  Mesh m = icosphere(0, 1.0);
  m.triangles.push_back({0, 1, 99});
  test::expect_input_error([&] { (void)build_topology(m); }, {"triangle 20", "point 99"});
  Mesh r = icosphere(0, 1.0);
  r.triangles.push_back({0, 1, 1});
  test::expect_input_error([&] { (void)build_topology(r); }, {"repeats point 1"});
}

TEST(Topology, RemovesUnreferencedPoints) {
  Mesh m;
  m.points = {{0, 0, 0}, {9, 9, 9}, {1, 0, 0}, {0, 1, 0}};
  m.triangles = {{0, 2, 3}};
  EXPECT_EQ(remove_unreferenced_points(m), 1u);
  ASSERT_EQ(m.points.size(), 3u);
  EXPECT_EQ(m.triangles[0], (Triangle{0, 1, 2}));
}

// The real meshes shipped for the seed's experiments load through the same reader.
struct RealMesh {
  const char* file;
  std::size_t points, triangles;
  bool closed;
};

class RealMeshes : public ::testing::TestWithParam<RealMesh> {};

TEST_P(RealMeshes, LoadWithTheirDocumentedCounts) {
  const RealMesh& r = GetParam();
  Mesh m = read_mesh(std::filesystem::path(SOFTLAB_SOURCE_DIR) / "data/meshes" / r.file);
  remove_unreferenced_points(m);
  EXPECT_EQ(m.points.size(), r.points);
  EXPECT_EQ(m.triangles.size(), r.triangles);
  const MeshTopology t = build_topology(m);
  EXPECT_TRUE(t.consistent_winding);
  EXPECT_EQ(t.closed(), r.closed);
  if (r.closed) {
    EXPECT_GT(signed_volume(m), 0.0);
  }
}

INSTANTIATE_TEST_SUITE_P(Shipped, RealMeshes,
                         ::testing::Values(RealMesh{"mannequin_head_4700.obj", 4700, 9346, false},
                                           RealMesh{"goblet.obj", 290, 576, true},
                                           RealMesh{"bunny_npm.obj", 1839, 3674, true},
                                           RealMesh{"head_cgal_sqrt3.obj", 4405, 8754, false}));

TEST(RealMeshesTopology, TheHeadHasOneBoundaryLoopAtTheNeck) {
  const Mesh m = read_mesh(std::filesystem::path(SOFTLAB_SOURCE_DIR) / "data/meshes/mannequin_head_4700.obj");
  EXPECT_EQ(boundary_loops(m).size(), 1u);
}

}  // namespace
}  // namespace softlab
