// SPDX-License-Identifier: MIT
// The .vtp frames hold the solver's state bit for bit, and the reader names what is wrong with a
// file. (tests/tools/vtk_series_test.py reads the same files with VTK's own reader.)
#include "run/vtk_files.hpp"
#include "run/vtk_frames.hpp"
#include "solver/scene/builtin_scenes.hpp"
#include "solver/world/make_body.hpp"
#include "test_util.hpp"

#include <cstring>

namespace softlab {
namespace {

template <class T, class V>
bool same_bits(const VtkArray& a, const std::vector<V>& v) {
  return a.bytes.size() == v.size() * sizeof(V) && std::memcmp(a.bytes.data(), v.data(), a.bytes.size()) == 0;
}

// The default scene (springs, SPH at β = 1, gas, gravity) at the first frame on the floor.
template <class Real>
World<Real> landed_world() {
  World<Real> w(load_scene("default"));
  for (int k = 0; k < 2000 && w.contacts() == 0; ++k) w.advance_frame();
  return w;
}

template <class Real>
void check_round_trip() {
  const World<Real> w = landed_world<Real>();
  ASSERT_GT(w.contacts(), 0u) << "the body never reached the floor";
  test::TempDir dir;
  write_vtp(files::Output::user(dir.path() / "f.vtp"), body_frame(w, 0));
  const VtkPolyData d = read_vtp(dir.path() / "f.vtp");
  const SoftBody<Real>& b = w.bodies()[0];
  EXPECT_EQ(d.time, w.time());
  EXPECT_EQ(d.points.type, sizeof(Real) == 8 ? VtkType::float64 : VtkType::float32);
  // Everything in the mesh's own numbering: stored point i is the file's point user_point(i).
  std::vector<Vec3<Real>> x(b.size()), v(b.size());
  std::vector<Real> density(b.size()), pressure(b.size());
  for (std::size_t i = 0; i < b.size(); ++i) {
    x[b.user_point(i)] = b.x[i];
    v[b.user_point(i)] = b.v[i];
    density[b.user_point(i)] = b.density[i];
    pressure[b.user_point(i)] = b.pressure[i];
  }
  EXPECT_TRUE((same_bits<Real>(d.points, x)));
  ASSERT_NE(d.point_array("velocity"), nullptr);
  EXPECT_TRUE((same_bits<Real>(*d.point_array("velocity"), v)));
  ASSERT_NE(d.point_array("density"), nullptr);
  EXPECT_TRUE((same_bits<Real>(*d.point_array("density"), density)));
  EXPECT_TRUE((same_bits<Real>(*d.point_array("pressure"), pressure)));
  // The triangles as the scene's mesh lists them.
  const Mesh mesh = build_mesh(w.scene().bodies[0].mesh, w.scene().bodies[0].scale, w.scene().bodies[0].translate);
  std::vector<std::uint32_t> tris;
  for (const Triangle& t : mesh.triangles) tris.insert(tris.end(), t.begin(), t.end());
  EXPECT_EQ(d.triangles, tris);
  // contact: 1 exactly where the point lies on the floor (y = 0) to within kContactDistance.
  const std::vector<double> contact = d.point_array("contact")->as_doubles();
  std::size_t touching = 0;
  for (std::size_t i = 0; i < b.size(); ++i) {
    EXPECT_EQ(contact[i], double(x[i].y()) <= kContactDistance ? 1.0 : 0.0) << "point " << i;
    touching += contact[i] == 1.0;
  }
  EXPECT_GT(touching, 0u);
}

TEST(VtkFrames, HoldTheStateBitForBitInDouble) { check_round_trip<double>(); }
TEST(VtkFrames, HoldTheStateBitForBitInFloat) { check_round_trip<float>(); }

TEST(VtkFrames, FrameZeroHasTheRestDensityAndNoPressure) {
  const World<double> w(load_scene("default"));
  const VtkPolyData d = body_frame(w, 0);
  const SoftBody<double>& b = w.bodies()[0];
  EXPECT_TRUE((same_bits<double>(*d.point_array("density"), b.in_user_order(b.rest_density()))));
  for (double p : d.point_array("pressure")->as_doubles()) ASSERT_EQ(p, 0.0);
  // The body is stored renumbered, but frame 0 lists the mesh's own points in its own order.
  const Mesh mesh = build_mesh(w.scene().bodies[0].mesh, w.scene().bodies[0].scale, w.scene().bodies[0].translate);
  EXPECT_TRUE((same_bits<double>(d.points, mesh.points)));
  std::size_t moved = 0;
  for (std::size_t i = 0; i < b.size(); ++i) moved += b.user_point(i) != i;
  EXPECT_GT(moved, b.size() / 2);  // (so the check above is not of an unchanged order)
}

TEST(VtkFrames, CollidersAreSurfacesTaggedByIndex) {
  Scene scene = load_scene("default");
  ColliderSpec ball;
  ball.kind = ColliderSpec::Kind::sphere;
  ball.center = Vec3d(0, 2, 0);
  ball.radius = 0.5;
  scene.colliders.push_back(ball);
  const VtkPolyData d = collider_surfaces(scene, Vec3d(1, 5, 0), 4.0);
  const std::vector<double> which = d.cell_data.at(0).as_doubles(), xyz = d.points.as_doubles();
  ASSERT_EQ(which.size(), d.triangles.size() / 3);
  EXPECT_EQ(which.front(), 0.0);  // the floor first, then the sphere
  EXPECT_EQ(which.back(), 1.0);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(xyz[3 * i + 1], 0.0) << "the floor's square lies in y = 0";
  for (std::size_t i = 4; i < xyz.size() / 3; ++i)
    EXPECT_NEAR(Vec3d(xyz[3 * i], xyz[3 * i + 1] - 2, xyz[3 * i + 2]).norm(), 0.5, 1e-12);
}

TEST(VtkFiles, ReaderNamesTheFileAndTheFault) {
  test::TempDir dir;
  VtkPolyData d;
  const std::vector<double> xyz{0, 0, 0, 1, 0, 0, 0, 1, 0};
  d.points = VtkArray::of<double>("Points", xyz, 3);
  d.triangles = {0, 1, 2};
  write_vtp(files::Output::user(dir.path() / "good.vtp"), d);
  const std::string good = test::read_text(dir.path() / "good.vtp");
  EXPECT_EQ(read_vtp(dir.path() / "good.vtp").triangles, d.triangles);
  const auto cut = dir.file("cut.vtp", good.substr(0, good.size() - 40));
  test::expect_input_error([&] { (void)read_vtp(cut); }, {"cut.vtp", "DataArray"});
  std::string big = good;
  big.replace(big.find("LittleEndian"), 12, "BigEndian");
  const auto be = dir.file("be.vtp", big);
  test::expect_input_error([&] { (void)read_vtp(be); }, {"be.vtp", "byte_order is not LittleEndian"});
  const auto other = dir.file("other.vtp", "<VTKFile type=\"UnstructuredGrid\">");
  test::expect_input_error([&] { (void)read_vtp(other); }, {"other.vtp", "not a VTK PolyData file"});
  std::string bad_index = good;
  const std::size_t at = bad_index.find("NumberOfPoints=\"3\"");
  bad_index.replace(at, 18, "NumberOfPoints=\"2\"");
  const auto idx = dir.file("idx.vtp", bad_index);
  test::expect_input_error([&] { (void)read_vtp(idx); }, {"idx.vtp", "NumberOfPoints"});
}

TEST(VtkFiles, CollectionRoundTrip) {
  test::TempDir dir;
  const std::vector<PvdEntry> e{{0.0, 0, "a.vtp"}, {0.1 + 0.2, 1, "b.vtp"}};
  write_pvd(files::Output::user(dir.path() / "run.pvd"), e);
  const std::vector<PvdEntry> r = read_pvd(dir.path() / "run.pvd");
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[1].time, 0.1 + 0.2);  // 17 digits: the time's bits
  EXPECT_EQ(r[1].part, 1);
  EXPECT_EQ(r[1].file, "b.vtp");
  const auto bad = dir.file("bad.pvd", "<VTKFile type=\"Collection\"><DataSet timestep=\"x\" file=\"a.vtp\"/>");
  test::expect_input_error([&] { (void)read_pvd(bad); }, {"bad.pvd", "DataSet 0", "timestep 'x'"});
}

}  // namespace
}  // namespace softlab
