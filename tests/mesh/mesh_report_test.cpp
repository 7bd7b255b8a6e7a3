// SPDX-License-Identifier: MIT
// The mesh report (solver/mesh/mesh_report.hpp) on meshes whose faults are known by
// construction, and the body builder's decisions from it: an unwelded, mis-wound or open mesh
// with gas is refused with its count and the key that repairs it, and the repair gives the body
// the intact mesh would.
#include "solver/mesh/mesh_report.hpp"
#include "solver/mesh/generators.hpp"
#include "solver/scene/library.hpp"
#include "solver/world/make_body.hpp"
#include "test_util.hpp"

#include <cmath>

namespace softlab {
namespace {

// Every triangle with corners of its own: the shape of the sphere, no shared edge.
Mesh unwelded(const Mesh& m) {
  Mesh out;
  for (const Triangle& t : m.triangles) {
    const Index base = static_cast<Index>(out.points.size());
    for (Index v : t) out.points.push_back(m.points[v]);
    out.triangles.push_back({base, base + 1, base + 2});
  }
  return out;
}

Mesh flipped(Mesh m, std::initializer_list<std::size_t> which) {
  for (std::size_t t : which) std::swap(m.triangles[t][1], m.triangles[t][2]);
  return m;
}

BodySpec with_gas(bool gas) {
  BodySpec spec = springs_only(100.0, 0.1, 1.0);
  if (gas) {
    spec.weights.gamma = 1.0;
    spec.pressure_n = 1.0;
  }
  return spec;
}

SoftBody<double> body_of(const Mesh& m, const BodySpec& spec) { return make_soft_body<double>(spec, m, "brute"); }

TEST(MeshReport, CountsAnIntactIcosphere) {
  const Mesh m = icosphere(2, 0.1);
  const MeshReport r = report_mesh(m);
  EXPECT_EQ(r.points, 162u);
  EXPECT_EQ(r.edges, 480u);
  EXPECT_EQ(r.triangles, 320u);
  EXPECT_EQ(r.components, 1u);
  EXPECT_TRUE(r.closed);
  EXPECT_TRUE(r.loops.empty());
  EXPECT_EQ(r.duplicate_points + r.miswound + r.nonmanifold_edges + r.degenerate_triangles, 0u);
  EXPECT_TRUE(r.orientable);
  EXPECT_NEAR(r.volume, 4.0 / 3.0 * M_PI * 1e-3, 0.05 * 4.0 / 3.0 * M_PI * 1e-3);  // inscribed: a little less
  EXPECT_GT(r.mean_edge, 0.02);
  EXPECT_LT(r.mean_edge, 0.04);
}

TEST(MeshReport, AnUnweldedMeshIsRefusedAndWeldsToTheIntactOne) {
  const Mesh intact = icosphere(2, 0.1), loose = unwelded(intact);
  const MeshReport r = report_mesh(loose);
  EXPECT_EQ(r.points, 960u);
  EXPECT_EQ(r.duplicate_points, 960u - 162u);
  EXPECT_EQ(r.edges, 960u);  // three per triangle, none shared
  EXPECT_EQ(r.welded_edges, 480u);
  EXPECT_EQ(r.components, 320u);
  EXPECT_TRUE(r.unwelded());
  test::expect_input_error([&] { (void)body_of(loose, with_gas(false)); },
                           {"not welded", "798 of 960 points", "960 edges, 480 once welded", "mesh.weld = true"});
  BodySpec spec = with_gas(true);
  spec.mesh.weld = true;
  const SoftBody<double> welded = body_of(loose, spec), reference = body_of(intact, with_gas(true));
  EXPECT_EQ(welded.size(), 162u);
  EXPECT_EQ(welded.topology().edges.size(), 480u);
  EXPECT_NEAR(welded.rest_volume(), reference.rest_volume(), 1e-15);
  EXPECT_NE(welded.settings->mesh.repairs.find("welded 798 point(s)"), std::string::npos);
}

TEST(MeshReport, MiswoundTrianglesAreNamedAndOrientWindsThemBack) {
  const Mesh intact = icosphere(2, 0.1), bad = flipped(intact, {5, 17});
  const MeshReport r = report_mesh(bad);
  EXPECT_EQ(r.miswound, 2u);
  EXPECT_EQ(r.first_miswound, (std::vector<std::size_t>{5, 17}));
  test::expect_input_error([&] { (void)body_of(bad, with_gas(false)); },
                           {"2 triangle(s) are wound against their neighbours: 5, 17", "mesh.orient = true"});
  BodySpec spec = with_gas(true);
  spec.mesh.orient = true;
  EXPECT_NEAR(body_of(bad, spec).rest_volume(), body_of(intact, with_gas(true)).rest_volume(), 1e-15);
  // Wound inward throughout: consistent, refused with gas, turned outward by orient.
  Mesh inward = intact;
  for (Triangle& t : inward.triangles) std::swap(t[1], t[2]);
  EXPECT_EQ(report_mesh(inward).miswound, 0u);
  EXPECT_LT(report_mesh(inward).volume, 0.0);
  test::expect_input_error([&] { (void)body_of(inward, with_gas(true)); }, {"wound inward", "mesh.orient = true"});
  EXPECT_NEAR(body_of(inward, spec).rest_volume(), body_of(intact, with_gas(true)).rest_volume(), 1e-15);
}

TEST(MeshReport, AnOpenMeshWithGasNeedsCloseHoles) {
  Mesh open = icosphere(2, 0.1);
  open.triangles.erase(open.triangles.begin() + 7);
  const MeshReport r = report_mesh(open);
  EXPECT_FALSE(r.closed);
  EXPECT_EQ(r.loops, (std::vector<std::size_t>{3}));
  test::expect_input_error([&] { (void)body_of(open, with_gas(true)); },
                           {"open (1 boundary loop(s) of 3 edges)", "gas", "mesh.close_holes = true"});
  EXPECT_NO_THROW((void)body_of(open, with_gas(false)));  // no gas: an open body as before
  BodySpec spec = with_gas(true);
  spec.mesh.close_holes = true;
  const SoftBody<double> capped = body_of(open, spec);
  EXPECT_EQ(capped.caps().size(), 1u);
  EXPECT_NE(capped.settings->mesh.repairs.find("capped 1 boundary loop(s)"), std::string::npos);
}

TEST(MeshReport, AMoebiusBandCannotBeWoundOneWay) {
  Mesh band;
  const int n = 8;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * i / n;
    band.points.push_back({std::cos(a), std::sin(a), 0.1});
    band.points.push_back({std::cos(a), std::sin(a), -0.1});
  }
  const auto top = [](int i) { return static_cast<Index>(2 * i); };
  const auto bottom = [](int i) { return static_cast<Index>(2 * i + 1); };
  for (int i = 0; i + 1 < n; ++i) {
    band.triangles.push_back({top(i), bottom(i), top(i + 1)});
    band.triangles.push_back({bottom(i), bottom(i + 1), top(i + 1)});
  }
  band.triangles.push_back({top(n - 1), bottom(n - 1), bottom(0)});  // the half twist
  band.triangles.push_back({bottom(n - 1), top(0), bottom(0)});
  EXPECT_FALSE(report_mesh(band).orientable);
  BodySpec spec = with_gas(false);
  spec.mesh.orient = true;
  test::expect_input_error([&] { (void)body_of(band, spec); }, {"cannot be wound one way"});
}

TEST(MeshReport, CrowdedSphNeighboursWarnAndAnAbsurdCountIsRefused) {
  BodySpec spec = springs_only(100.0, 0.1, 1.0);
  spec.name = "small";
  spec.weights.beta = 1.0;
  const Mesh m = icosphere(3, 0.1);  // 642 points, about 0.016 m apart
  spec.sph_h = 0.02;
  const std::string fine = describe(body_of(m, spec).settings->mesh, "");
  EXPECT_NE(fine.find("SPH at h = 0.02 m"), std::string::npos) << fine;
  EXPECT_EQ(fine.find("warning"), std::string::npos) << fine;
  spec.sph_h = 0.08;  // the default sphere's h on a body a sixth of its size
  const std::string crowded = describe(body_of(m, spec).settings->mesh, "");
  EXPECT_NE(crowded.find("warning: more than 60 SPH neighbours"), std::string::npos) << crowded;
  EXPECT_NE(crowded.find("gives about 30"), std::string::npos) << crowded;
  spec.sph_h = 0.3;  // the whole body inside every point's radius: 641 neighbours each
  test::expect_input_error([&] { (void)body_of(m, spec); },
                           {"body 'small'", "641 neighbours a point", "more than 500", "body.sph.h to about"});
}

}  // namespace
}  // namespace softlab

namespace softlab {
namespace {

// A mesh flat across x (every point at x = 0): the coincidence test once compared every pair in
// a window along x, so this 62,500-point sheet took of the order of 10^9 comparisons.
TEST(MeshReport, ASheetFlatAcrossOneAxisIsReportedAndWelded) {
  const int n = 250;
  Mesh sheet;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) sheet.points.push_back({0.0, 0.01 * i, 0.01 * j});
  const auto at = [n](int i, int j) { return static_cast<Index>(i * n + j); };
  for (int i = 0; i + 1 < n; ++i)
    for (int j = 0; j + 1 < n; ++j) {
      sheet.triangles.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      sheet.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  const MeshReport r = report_mesh(sheet);
  EXPECT_EQ(r.duplicate_points, 0u);
  EXPECT_EQ(r.welded_edges, r.edges);
  EXPECT_EQ(r.loops, (std::vector<std::size_t>{4u * (n - 1)}));
  EXPECT_EQ(r.miswound, 0u);
  // The same sheet with every triangle's corners its own: 371,004 points, welded back to 62,500.
  Mesh loose = unwelded(sheet);
  EXPECT_EQ(weld(loose, report_mesh(loose).weld_tolerance), 6u * (n - 1) * (n - 1) - sheet.points.size());
  EXPECT_EQ(loose.points.size(), sheet.points.size());
  EXPECT_EQ(report_mesh(loose).edges, r.edges);
}

}  // namespace
}  // namespace softlab
