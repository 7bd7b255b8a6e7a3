// SPDX-License-Identifier: MIT
// Scene files and --set values a hostile or careless user would give: deep nesting, values past
// their physical range, scenes past the limits, bytes that are not text, files that are not files.
#include "scene/scene_text.hpp"
#include "solver/scene/scene.hpp"
#include "test_util.hpp"

#include <filesystem>
#include <fstream>

namespace softlab {
namespace {

using test::expect_input_error;
using test::expect_usage_error;

using test::kBody;
using test::parse;

TEST(HostileScenes, DeepNestingHugeValuesAndBadBytesAreRefused) {
  std::string deep = "x = ";
  for (int i = 0; i < 5000; ++i) deep += "[";
  expect_input_error([&] { (void)parse(deep); }, {"s.toml:1:"});
  expect_input_error([] { (void)parse("[simulation]\nframes = 99999999999999\n" + kBody); },
                     {"simulation.frames", "out of range"});
  expect_input_error([] { (void)parse(kBody + "mass = 1e400\n"); }, {"s.toml:4:"});
  expect_input_error([] { (void)parse(std::string("name = \"\xff\xfe\"\n") + kBody); }, {"s.toml:1:"});
  expect_input_error([] { (void)parse(kBody + "name = \"" + std::string(100000, 'a') + "\"\nname = 2\n"); },
                     {"s.toml:"});
}

// Finite is not enough: each value must lie in the range its unit allows, and what is derived
// from the values (a plane's normal, the points after scale) is checked once too.
TEST(HostileScenes, ValuesOutsideTheirPhysicalRangeAreRefusedByName) {
  const std::string plane = "[[collider]]\ntype = \"plane\"\n";
  expect_input_error([&] { (void)parse(kBody + plane + "point = [1e300, 0, 0]\n"); },
                     {"collider[0].point", "within +-1e+06 m"});
  expect_input_error([&] { (void)parse(kBody + plane + "normal = [1e300, 1e300, 0]\n"); },
                     {"collider[0].normal", "within"});
  expect_input_error([&] { (void)parse(kBody + plane + "normal = [0, 1e-300, 0]\n"); },
                     {"collider[0].normal", "must not be zero"});
  expect_input_error([&] { (void)parse("[simulation]\ncontact_distance = 1e300\n" + kBody); },
                     {"simulation.contact_distance", "within"});
  expect_input_error([&] { (void)parse("[simulation]\ndt = 1e-300\n" + kBody); },
                     {"simulation.dt", "at least 1e-12 s"});
  expect_input_error([&] { (void)parse(kBody + "velocity = [0, -1e9, 0]\n"); }, {"body[0].velocity", "m/s"});
  EXPECT_NO_THROW((void)parse(kBody + plane + "point = [0, -2, 0]\nnormal = [0, 3, 0]\n"));
}

// Limits before allocation: the bodies of a lattice and the points of a generator are counted
// from the scene's numbers, and refused with the field and the limit's name.
TEST(HostileScenes, ScenesOverTheLimitsAreRefusedBeforeAnythingIsBuilt) {
  expect_input_error([&] { (void)parse(kBody + "copies = [1000, 1000, 1000]\n"); },
                     {"body[0].copies", "1e+09 bodies", "--limit bodies=N"});
  expect_input_error([] { (void)parse("[[body]]\nmesh = { generator = \"icosphere\", subdivisions = 15 }\n"); },
                     {"body[0].mesh", "icosphere makes", "--limit points=N"});
  expect_input_error(
      [] { (void)parse("[[body]]\ncopies = [100, 100, 1]\nmesh = { generator = \"icosphere\", subdivisions = 6 }\n"); },
      {"body[0].mesh", "over the lattice's copies"});
}

TEST(HostileScenes, DottedKeysAndNestingPastTheDepthLimitAreRefusedBeforeToml) {
  std::string key = "a";
  for (int i = 0; i < 30000; ++i) key += ".a";
  expect_input_error([&] { (void)parse("[" + key + "]\n" + kBody); }, {"s.toml:1:", "nest", "deep"});
  expect_input_error([&] { (void)parse(key + " = 1\n" + kBody); }, {"s.toml:1:", "nest"});
  std::string inline_tables = "x = ";
  for (int i = 0; i < 200; ++i) inline_tables += "{ a = ";
  expect_input_error([&] { (void)parse(inline_tables + "1"); }, {"s.toml:1:", "nest"});
  // Dots inside strings, numbers and comments are not keys.
  EXPECT_NO_THROW((void)parse("name = \"a.b.c.d.e.f.g.h.i.j.k.l.m.n.o.p.q.r.s.t.u.v.w.x.y.z.a.b.c.d.e.f.g\"\n" + kBody +
                              "# a.b.c.d.e.f.g.h.i.j.k.l.m.n.o.p.q.r.s.t.u.v.w.x.y.z.a.b.c.d.e.f.g\nmass = 1.25\n"));
  // A string cut off by the end of the text right after a backslash (found by fuzz_scene: the
  // scan stepped past the end).
  expect_input_error([] { (void)parse(std::string("[a.\"b\\")); }, {"s.toml:"});
  expect_input_error([] { (void)parse(std::string("name = \"\"\"x\\")); }, {"s.toml:"});
  std::vector<Override> deep{{key, "1"}};
  expect_usage_error([&] { (void)parse_scene(kBody, "s.toml", ".", deep); }, {"--set", "components", "key_depth"});
}

TEST(HostileScenes, CrlfLineEndsAreAccepted) {
  const Scene s = parse("[simulation]\r\ndt = 0.002\r\n[[body]]\r\nmesh = { generator = \"icosphere\" }\r\n");
  EXPECT_EQ(s.dt, 0.002);
}

TEST(HostileScenes, DirectoriesAreRefused) {
  test::TempDir dir;
  std::filesystem::create_directories(dir.path() / "scene.toml");
  expect_input_error([&] { (void)load_scene((dir.path() / "scene.toml").string()); }, {"scene.toml", "is a directory"});
}

TEST(HostileScenes, UnreadableFilesAreRefused) {
  // /proc/self/mem opens but every read at offset 0 fails, even for root.
  expect_input_error([] { (void)load_scene("/proc/self/mem"); }, {"/proc/self/mem", "read"});
  test::TempDir dir;
  const auto locked = dir.file("locked.toml", kBody);
  std::filesystem::permissions(locked, std::filesystem::perms::none);
  if (!std::ifstream(locked).good())  // permissions bind only when not running as root
    expect_input_error([&] { (void)load_scene(locked.string()); }, {"locked.toml", "cannot be opened"});
}

}  // namespace
}  // namespace softlab
