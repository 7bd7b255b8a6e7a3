// SPDX-License-Identifier: MIT
#include "solver/mesh/mesh_io.hpp"
#include "solver/mesh/generators.hpp"
#include "test_util.hpp"

#include <cstring>

namespace softlab {
namespace {

using test::expect_input_error;

TEST(ObjReader, ReadsATetrahedronWithSlashesAndRelativeIndices) {
  const Mesh m = parse_obj(
      "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nvn 0 0 1\nf 1/1/1 3//1 2\nf -4 -3 -1\nf 2 3 4\nf 1 4 3\n", "t.obj");
  ASSERT_EQ(m.points.size(), 4u);
  ASSERT_EQ(m.triangles.size(), 4u);
  EXPECT_EQ(m.triangles[0], (Triangle{0, 2, 1}));
  EXPECT_EQ(m.triangles[1], (Triangle{0, 1, 3}));
}

TEST(ObjReader, BadIndexNamesFileAndLine) {
  expect_input_error([] { (void)parse_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n", "a.obj"); },
                     {"a.obj:4:", "bad face index 'x'"});
}

TEST(ObjReader, OutOfRangeIndexNamesTheLineThatUsedIt) {
  expect_input_error([] { (void)parse_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 7\n", "a.obj"); },
                     {"a.obj:5:", "face index 7 is out of range", "3 vertices"});
  expect_input_error([] { (void)parse_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", "a.obj"); }, {"a.obj:4:", "index 0"});
  expect_input_error([] { (void)parse_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -9\n", "a.obj"); },
                     {"a.obj:4:", "before the first vertex"});
}

TEST(ObjReader, NonFiniteCoordinatesAreRefused) {
  expect_input_error([] { (void)parse_obj("v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n", "n.obj"); },
                     {"n.obj:2:", "vertex 2", "non-finite"});
  expect_input_error([] { (void)parse_obj("v 0 0 0\nv 1 0 0\nv 0 inf 0\nf 1 2 3\n", "n.obj"); },
                     {"n.obj:3:", "non-finite"});
}

TEST(ObjReader, TruncatedAndEmptyFilesAreRefused) {
  expect_input_error([] { (void)parse_obj("v 0 0 0\nv 1 0 0\nv 0 1", "t.obj"); }, {"t.obj:3:", "3 coordinates"});
  expect_input_error([] { (void)parse_obj("", "e.obj"); }, {"e.obj", "no vertices"});
  expect_input_error([] { (void)parse_obj("# only a comment\n", "e.obj"); }, {"no vertices"});
  expect_input_error([] { (void)parse_obj("v 0 0 0\nv 1 0 0\n", "nf.obj"); }, {"nf.obj", "no faces"});
  MeshReadOptions points_only;
  points_only.require_triangles = false;
  EXPECT_EQ(parse_obj("v 0 0 0\nv 1 0 0\n", "p.obj", points_only).points.size(), 2u);
}

TEST(ObjReader, PolygonsAreTriangulatedOrRefusedAsAsked) {
  const std::string quad = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n";
  MeshReadReport report;
  const Mesh m = parse_obj(quad, "q.obj", {}, &report);
  EXPECT_EQ(m.triangles.size(), 2u);
  EXPECT_EQ(report.polygons_triangulated, 1u);
  MeshReadOptions strict;
  strict.triangulate_polygons = false;
  expect_input_error([&] { (void)parse_obj(quad, "q.obj", strict); }, {"q.obj:5:", "4 corners", "only triangles"});
  expect_input_error([] { (void)parse_obj("v 0 0 0\nv 1 0 0\nf 1 2\n", "l.obj"); }, {"l.obj:3:", "2 corner(s)"});
  expect_input_error([] { (void)parse_obj("v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 2\n", "d.obj"); },
                     {"d.obj:4:", "repeats a corner"});
}

TEST(ObjReader, CrlfLineEndsAreAccepted) {
  const Mesh m = parse_obj("v 0 0 0\r\nv 1 0 0\r\nv 0 1 0\r\nf 1 2 3\r\n", "crlf.obj");
  EXPECT_EQ(m.triangles.size(), 1u);
}

TEST(MeshFiles, MissingFilesDirectoriesAndUnknownExtensionsAreRefused) {
  test::TempDir dir;
  expect_input_error([&] { (void)read_mesh(dir.path() / "none.obj"); }, {"none.obj", "no such file"});
  std::filesystem::create_directories(dir.path() / "d.obj");
  expect_input_error([&] { (void)read_mesh(dir.path() / "d.obj"); }, {"d.obj", "is a directory"});
  const auto stl = dir.file("m.stl", "solid x\n");
  expect_input_error([&] { (void)read_mesh(stl); }, {"m.stl", "unknown mesh format"});
}

TEST(MeshFiles, ObjAndPlyRoundTripExactly) {
  test::TempDir dir;
  const Mesh m = icosphere(2, 0.3);
  for (const char* name : {"s.obj", "s_ascii.ply", "s_binary.ply"}) {
    const auto path = dir.path() / name;
    if (std::strcmp(name, "s.obj") == 0)
      write_obj(files::Output::user(path), m.points, m.triangles);
    else
      write_ply(files::Output::user(path), m.points, m.triangles, std::strcmp(name, "s_binary.ply") == 0);
    const Mesh back = read_mesh(path);
    ASSERT_EQ(back.points.size(), m.points.size()) << name;
    ASSERT_EQ(back.triangles, m.triangles) << name;
    for (std::size_t i = 0; i < m.points.size(); ++i) EXPECT_EQ(back.points[i], m.points[i]) << name;
    EXPECT_FALSE(std::filesystem::exists(path.string() + ".tmp"));
  }
}

std::string ply_header(const std::string& format, std::size_t v, std::size_t f) {
  return "ply\nformat " + format + " 1.0\nelement vertex " + std::to_string(v) +
         "\nproperty float x\nproperty float y\nproperty float z\nelement face " + std::to_string(f) +
         "\nproperty list uchar int vertex_indices\nend_header\n";
}

TEST(PlyReader, ReadsAsciiWithExtraPropertiesAndQuads) {
  const std::string text =
      "ply\nformat ascii 1.0\ncomment hi\nelement vertex 4\nproperty float x\nproperty float y\n"
      "property float z\nproperty uchar red\nelement face 1\nproperty list uchar int vertex_indices\n"
      "end_header\n0 0 0 255\n1 0 0 0\n1 1 0 0\n0 1 0 0\n4 0 1 2 3\n";
  const Mesh m = parse_ply(text, "q.ply");
  EXPECT_EQ(m.points.size(), 4u);
  EXPECT_EQ(m.triangles.size(), 2u);
}

TEST(PlyReader, AsciiErrorsNameTheLine) {
  const std::string h = ply_header("ascii", 3, 1);  // 9 header lines: data from line 10
  expect_input_error([&] { (void)parse_ply(h + "0 0 0\n1 0 0\n0 1 0\n3 0 1 5\n", "a.ply"); },
                     {"a.ply:13:", "uses vertex 5", "3 vertices"});
  expect_input_error([&] { (void)parse_ply(h + "0 0 0\nnan 0 0\n0 1 0\n3 0 1 2\n", "a.ply"); },
                     {"a.ply:11:", "non-finite"});
  expect_input_error([&] { (void)parse_ply(h + "0 0 0\n1 0 0\n", "a.ply"); }, {"a.ply", "truncated"});
  expect_input_error([&] { (void)parse_ply(h + "0 0 0\n1 0 0\n0 1 0\n3 0 1\n", "a.ply"); },
                     {"a.ply:13:", "data ends first"});
  expect_input_error([&] { (void)parse_ply(h + "0 0 0\n1 x 0\n0 1 0\n3 0 1 2\n", "a.ply"); },
                     {"a.ply:11:", "bad number 'x'"});
}

TEST(PlyReader, HeaderErrorsAreRefused) {
  expect_input_error([] { (void)parse_ply("plx\n", "m.ply"); }, {"m.ply:1:", "not a PLY"});
  expect_input_error([] { (void)parse_ply("ply\nformat ascii 1.0\nelement vertex 3\n", "m.ply"); },
                     {"m.ply", "no end_header"});
  expect_input_error([] { (void)parse_ply("ply\nformat binary_big_endian 1.0\nend_header\n", "m.ply"); },
                     {"m.ply:2:", "big-endian"});
  expect_input_error([] { (void)parse_ply("ply\nformat ascii 1.0\nproperty float x\nend_header\n", "m.ply"); },
                     {"m.ply:3:", "property before any element"});
}

TEST(PlyReader, AbsurdCountsAreRefusedBeforeAllocating) {
  const std::string h = ply_header("binary_little_endian", 1000000000000ULL, 1);
  expect_input_error([&] { (void)parse_ply(h + std::string(64, '\0'), "huge.ply"); },
                     {"huge.ply:3:", "1000000000000", "truncated or corrupt"});
}

TEST(PlyReader, BinaryTruncationAndBadIndicesNameTheElement) {
  std::string body;
  const float v[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  body.append(reinterpret_cast<const char*>(v), sizeof v);
  std::string face(1, '\3');
  const int idx[3] = {0, 1, 9};
  face.append(reinterpret_cast<const char*>(idx), sizeof idx);
  const std::string h = ply_header("binary_little_endian", 3, 1);
  expect_input_error([&] { (void)parse_ply(h + body + face, "b.ply"); }, {"b.ply", "binary face 0", "uses vertex 9"});
  expect_input_error([&] { (void)parse_ply(h + body + face.substr(0, 6), "b.ply"); },
                     {"b.ply", "binary face 0", "truncated"});
  const int good[3] = {0, 1, 2};
  std::string ok(1, '\3');
  ok.append(reinterpret_cast<const char*>(good), sizeof good);
  EXPECT_EQ(parse_ply(h + body + ok, "b.ply").triangles.size(), 1u);
}

// A header names its columns; a first line with a number in it is data, and a typo there is an
// error like on any other line (it was once taken for a header and dropped without a word).
TEST(PointFiles, OnlyAFirstLineWithoutNumbersIsAHeader) {
  EXPECT_EQ(parse_point_csv("x,y,z\n1,2,3\n", "p.csv").size(), 1u);
  EXPECT_EQ(parse_point_csv("1,2,3\n4 5 6\n", "p.csv").size(), 2u);
  test::expect_input_error([] { (void)parse_point_csv("1,2,3x\n4,5,6\n", "p.csv"); }, {"p.csv:1:", "bad number"});
  test::expect_input_error([] { (void)parse_point_csv("x,2,3\n4,5,6\n", "p.csv"); }, {"p.csv:1:", "bad number"});
}

}  // namespace
}  // namespace softlab

namespace softlab {
namespace {

TEST(PlyReader, AFaceAnnouncingABillionCornersIsRefusedBeforeAllocating) {
  const std::string h = ply_header("ascii", 3, 1);
  test::expect_input_error([&] { (void)parse_ply(h + "0 0 0\n1 0 0\n0 1 0\n1000000000 0 1 2\n", "big.ply"); },
                           {"big.ply:13:", "1000000000 items", "data ends first"});
  std::string body;
  const float v[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  body.append(reinterpret_cast<const char*>(v), sizeof v);
  std::string face(1, '\0');
  const std::string bin_header =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uint int vertex_indices\nend_header\n";
  const std::uint32_t corners = 1000000000u;
  face.assign(reinterpret_cast<const char*>(&corners), 4);
  face.append(std::string(12, '\0'));
  test::expect_input_error([&] { (void)parse_ply(bin_header + body + face, "big.ply"); },
                           {"big.ply", "binary face 0", "1000000000 items"});
}

// An ASCII list count is read as a double and can exceed every integer type (binary count types
// are integers, checked in the header); the message must not convert it to one.
TEST(PlyReader, ListCountsBeyondEveryIntegerAreRefusedWithTheirValue) {
  const std::string h = ply_header("ascii", 3, 1);
  test::expect_input_error([&] { (void)parse_ply(h + "0 0 0\n1 0 0\n0 1 0\n1e30 0 1 2\n", "big.ply"); },
                           {"big.ply:13:", "1000000000000000019884624838656 items", "data ends first"});
  test::expect_input_error([&] { (void)parse_ply(h + "0 0 0\n1 0 0\n0 1 0\ninf 0 1 2\n", "inf.ply"); },
                           {"inf.ply:13:", "bad list count"});
}

}  // namespace
}  // namespace softlab
