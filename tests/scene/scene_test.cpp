// SPDX-License-Identifier: MIT
#include "solver/scene/scene.hpp"
#include "scene/scene_text.hpp"
#include "solver/scene/builtin_scenes.hpp"
#include "solver/scene/schema.hpp"
#include "test_util.hpp"

#include <fstream>

namespace softlab {
namespace {

using test::expect_input_error;
using test::expect_usage_error;

using test::kBody;
using test::parse;

TEST(Scene, TheDefaultSceneIsBuiltInAndHasEveryForceOn) {
  const Scene s = load_scene("default");
  ASSERT_EQ(s.bodies.size(), 1u);
  const BodySpec& b = s.bodies[0];
  EXPECT_EQ(b.mesh.generator, "uv_sphere");
  EXPECT_EQ(b.mesh.segments, 32);
  EXPECT_EQ(b.mesh.rings, 63);
  EXPECT_GT(b.weights.alpha, 0);
  EXPECT_GT(b.weights.beta, 0);
  EXPECT_GT(b.weights.gamma, 0);
  EXPECT_GT(b.weights.delta, 0);
  EXPECT_GT(b.pressure_n, 0);
  ASSERT_EQ(s.colliders.size(), 1u);
  EXPECT_EQ(s.colliders[0].kind, ColliderSpec::Kind::plane);
}

TEST(Scene, EveryBuiltInSceneParses) {
  for (const BuiltinScene& b : builtin_scenes()) EXPECT_NO_THROW((void)load_scene(b.name)) << b.name;
}

TEST(Scene, ReadsEveryField) {
  const Scene s = parse(R"(
name = "all"
[simulation]
dt = 0.002
frames = 7
substeps = 3
integrator = "kang_desbrun"
backend = "brute"
gravity = [0, 0, -1]
max_speed = 9
[[body]]
name = "b"
mesh = { generator = "uv_sphere", segments = 8, rings = 6, radius = 0.2 }
translate = [1, 2, 3]
scale = 2
velocity = [0, 1, 0]
mass = 3
weights = { alpha = 2, beta = 0.5, gamma = 0.25, delta = 0 }
spring = { ks = 10, kd = 1, damping = "isotropic" }
sph = { h = 0.3, k = 4, rho0 = 5, mu = 6, pressure_form = "seed_difference" }
pressure = { N = 7, volume = "bounding_box", area = "full" }
[[collider]]
type = "sphere"
center = [0, -1, 0]
radius = 0.5
restitution = 0.5
friction = 0.1
)");
  EXPECT_EQ(s.name, "all");
  EXPECT_EQ(s.dt, 0.002);
  EXPECT_EQ(s.frames, 7);
  EXPECT_EQ(s.substeps, 3);
  EXPECT_EQ(s.integrator, "kang_desbrun");
  EXPECT_EQ(s.gravity, Vec3d(0, 0, -1));
  const BodySpec& b = s.bodies.at(0);
  EXPECT_EQ(b.translate, Vec3d(1, 2, 3));
  EXPECT_EQ(b.scale, 2);
  EXPECT_EQ(b.mass, 3);
  EXPECT_EQ(b.weights.alpha, 2);
  EXPECT_EQ(b.weights.delta, 0);
  EXPECT_EQ(b.damping, DampingForm::isotropic);
  EXPECT_EQ(b.sph_h, 0.3);
  EXPECT_EQ(b.sph_rho0.value(), 5);
  EXPECT_EQ(b.sph_form, SphPressureForm::seed_difference);
  EXPECT_EQ(b.pressure_n, 7);
  EXPECT_EQ(b.volume, VolumeMode::bounding_box);
  EXPECT_EQ(b.area, AreaMode::full);
  EXPECT_EQ(s.colliders.at(0).kind, ColliderSpec::Kind::sphere);
  EXPECT_EQ(s.colliders.at(0).radius, 0.5);
}

TEST(SceneValidation, AlphaMustBePositive) {
  expect_input_error([] { (void)parse(kBody + "weights = { alpha = 0 }\n"); },
                     {"s.toml:4:", "body[0].weights.alpha", "must be > 0"});
  expect_input_error([] { (void)parse(kBody + "weights = { alpha = -1 }\n"); }, {"body[0].weights.alpha", "(got -1)"});
}

TEST(SceneValidation, NegativeBetaGammaDeltaAreRefused) {
  for (const char* w : {"beta", "gamma", "delta"})
    expect_input_error([&] { (void)parse(kBody + "weights = { " + w + " = -0.5 }\n"); },
                       {std::string("body[0].weights.") + w, "must be >= 0"});
}

TEST(SceneValidation, NaNAndInfAreRefusedByName) {
  expect_input_error([] { (void)parse(kBody + "mass = nan\n"); }, {"s.toml:4:", "body[0].mass", "finite"});
  expect_input_error([] { (void)parse("[simulation]\ndt = inf\n" + kBody); }, {"s.toml:2:", "simulation.dt", "finite"});
  expect_input_error([] { (void)parse(kBody + "translate = [0, nan, 0]\n"); }, {"body[0].translate", "not finite"});
}

TEST(SceneValidation, NonPositiveMassAndSupportRadiusAreRefused) {
  expect_input_error([] { (void)parse(kBody + "mass = 0\n"); }, {"body[0].mass", "must be > 0"});
  expect_input_error([] { (void)parse(kBody + "sph = { h = -0.1 }\n"); }, {"body[0].sph.h", "must be > 0"});
  expect_input_error([] { (void)parse("[simulation]\ndt = 0\n" + kBody); }, {"simulation.dt", "must be > 0"});
}

TEST(SceneValidation, UnknownKeysAreRefusedWithTheirLine) {
  expect_input_error([] { (void)parse(kBody + "spring = { ks = 1, kss = 2 }\n"); },
                     {"s.toml:4:", "body[0].spring.kss", "unknown key"});
  expect_input_error([] { (void)parse("colour = 1\n" + kBody); }, {"s.toml:1:", "colour", "unknown key"});
  expect_input_error([] { (void)parse("[simulation]\nstep = 1\n" + kBody); }, {"simulation.step", "unknown key"});
}

TEST(SceneValidation, MissingMeshFileIsNamed) {
  expect_input_error([] { (void)parse("[[body]]\nmesh = { file = \"no_such_mesh.obj\" }\n"); },
                     {"s.toml:2:", "body[0].mesh.file", "no_such_mesh.obj", "not found"});
}

TEST(SceneValidation, BadChoicesAndTypesAreExplained) {
  expect_input_error([] { (void)parse("[simulation]\nintegrator = \"verlet\"\n" + kBody); },
                     {"simulation.integrator", "verlet", "symplectic_euler"});
  expect_input_error([] { (void)parse(kBody + "spring = { damping = \"viscous\" }\n"); },
                     {"body[0].spring.damping", "axial, isotropic"});
  expect_input_error([] { (void)parse(kBody + "mass = \"heavy\"\n"); }, {"body[0].mass", "must be a number"});
  expect_input_error([] { (void)parse("[simulation]\nframes = 1.5\n" + kBody); }, {"simulation.frames", "integer"});
  expect_input_error([] { (void)parse("[[body]]\nmesh = { generator = \"cube\" }\n"); }, {"unknown generator 'cube'"});
  expect_input_error([] { (void)parse("[[body]]\nmass = 1\n"); }, {"body[0].mesh", "missing"});
  expect_input_error([] { (void)parse("name = \"x\"\n"); }, {"no [[body]]"});
  expect_input_error([] { (void)parse(kBody + "[[collider]]\ntype = \"plane\"\nnormal = [0, 0, 0]\n"); },
                     {"collider[0].normal", "must not be zero"});
  expect_input_error([] { (void)parse(kBody + "[[collider]]\ntype = \"plane\"\nrestitution = 2\n"); },
                     {"collider[0].restitution", "[0, 1]"});
}

TEST(SceneValidation, TomlSyntaxErrorsNameTheLine) {
  expect_input_error([] { (void)parse("[simulation]\ndt = = 1\n"); }, {"s.toml:2:"});
}

TEST(SceneFiles, MeshFilesResolveBesideTheSceneThenInTheMeshFolder) {
  test::TempDir dir;
  (void)dir.file("tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  const auto scene = dir.file("s.toml", "[[body]]\nmesh = { file = \"tri.obj\" }\n");
  EXPECT_EQ(load_scene(scene.string()).bodies[0].mesh.file, dir.path() / "tri.obj");
  const auto glass = dir.file("g.toml", "[[body]]\nmesh = { file = \"goblet.obj\" }\n");
  EXPECT_EQ(load_scene(glass.string()).bodies[0].mesh.file.filename(), "goblet.obj");
  expect_input_error([] { (void)load_scene("no_such_scene"); }, {"no_such_scene", "built-in: cloth, default"});
}

// ---- overrides (--set), cases and presets ----

const std::string kTwoBodies = R"(
[[body]]
name = "a"
mesh = { generator = "icosphere", subdivisions = 1, radius = 0.1 }
[[body]]
name = "b"
mesh = { generator = "icosphere", subdivisions = 1, radius = 0.1 }
weights = { alpha = 2.0 }
[[collider]]
type = "plane"
[[collider]]
type = "mesh"
file = "goblet.obj"
mode = "points"
[case.soft]
alpha = 0.5
ks = 7
[case.bad]
alpha = -1
)";

Scene with(std::vector<Override> o) { return parse_scene(kTwoBodies, "two.toml", mesh_dir(), o); }

TEST(SceneOverrides, ShortKeysReachEveryBody) {
  const Scene s = with({{"alpha", "0.25"}, {"ks", "1e4"}, {"dt", "0.002"}, {"integrator", "rk4"}});
  for (const BodySpec& b : s.bodies) {
    EXPECT_EQ(b.weights.alpha, 0.25);
    EXPECT_EQ(b.ks, 1e4);
  }
  EXPECT_EQ(s.dt, 0.002);
  EXPECT_EQ(s.integrator, "rk4");
}

TEST(SceneOverrides, DottedPathsAndIntegersWork) {
  const Scene s = with({{"body.spring.kd", "3"}, {"simulation.frames", "17"}, {"collider.friction", "0.9"}});
  EXPECT_EQ(s.bodies[1].kd, 3.0);
  EXPECT_EQ(s.frames, 17);
  EXPECT_EQ(s.colliders[0].friction, 0.9);
  EXPECT_EQ(s.colliders[1].friction, 0.9);
}

TEST(SceneOverrides, ColliderModeChangesOnlyMeshColliders) {
  const Scene s = with({{"collider_mode", "triangles"}});
  EXPECT_EQ(s.colliders[1].mode, MeshColliderMode::triangles);
  EXPECT_EQ(with({}).colliders[1].mode, MeshColliderMode::points);
}

TEST(SceneOverrides, BadKeysAndValuesAreRefusedLikeTheFile) {
  expect_input_error([] { (void)with({{"alhpa", "1"}}); }, {"alhpa", "unknown key"});
  expect_input_error([] { (void)with({{"alpha", "0"}}); }, {"body[0].weights.alpha", "must be > 0"});
  expect_input_error([] { (void)with({{"integrator", "leapfrog"}}); }, {"unknown integrator 'leapfrog'"});
  expect_input_error([] { (void)with({{"frames", "many"}}); }, {"simulation.frames", "integer"});
  expect_usage_error([] { (void)parse_override("alpha"); }, {"expected KEY=VALUE"});
}

TEST(SceneOverrides, ArraysAreSetAsTomlArrays) {
  const Scene s = with({{"simulation.gravity", "[0, -5, 0.5]"}, {"body.translate", "[1,2,3]"}});
  EXPECT_EQ(s.gravity, Vec3d(0, -5, 0.5));
  EXPECT_EQ(s.bodies[0].translate, Vec3d(1, 2, 3));
  expect_input_error([] { (void)with({{"simulation.gravity", "[0, -5]"}}); }, {"simulation.gravity", "3 numbers"});
  expect_usage_error(
      [] {
        (void)with({{"simulation.gravity", "[0, -5"}});
      },
      {"--set simulation.gravity", "not a TOML array"});
}

TEST(SceneOverrides, CasesApplyTheirAssignmentsAndAreListed) {
  const Scene s = with({{"case", "soft"}});
  EXPECT_EQ(s.bodies[0].weights.alpha, 0.5);
  EXPECT_EQ(s.bodies[1].ks, 7.0);
  expect_input_error([] { (void)with({{"case", "hard"}}); }, {"no [case.hard]", "bad, soft"});
  expect_input_error([] { (void)with({{"case", "bad"}}); }, {"must be > 0", "(with case=bad)"});
  EXPECT_EQ(scene_cases("wine_glass"), (std::vector<std::string>{"A", "B", "C", "D", "E", "F"}));
}

TEST(SceneOverrides, PresetsSetTheFourWeights) {
  ASSERT_EQ(presets().size(), 7u);  // seed 3.3.1 ... 3.3.7
  const Scene s = with({{"preset", "underwater_cloth"}});
  for (const BodySpec& b : s.bodies) {
    EXPECT_EQ(b.weights.alpha, 1.0);
    EXPECT_EQ(b.weights.beta, 1.0);
    EXPECT_EQ(b.weights.gamma, 0.0);
    EXPECT_EQ(b.weights.delta, 1.0);
  }
  expect_input_error([] { (void)with({{"preset", "jelly"}}); }, {"unknown preset", "primo"});
  for (const Preset& p : presets())
    EXPECT_NO_THROW((void)load_scene(p.scene, std::vector<Override>{{"preset", std::string(p.name)}})) << p.name;
}

TEST(SceneOverrides, CopiesMakeALatticeOfBodies) {
  const Scene s = parse(R"(
[[body]]
name = "blob"
mesh = { generator = "icosphere", subdivisions = 1, radius = 0.1 }
copies = [2, 1, 3]
spacing = [1.0, 0.0, 0.5]
)");
  ASSERT_EQ(s.bodies.size(), 6u);
  EXPECT_EQ(s.bodies[5].name, "blob_5");
  EXPECT_EQ(s.bodies[5].translate, Vec3d(1.0, 0.0, 1.0));
  expect_input_error([] { (void)parse(kBody + "copies = [0, 1, 1]\n"); }, {"copies", "1..1000"});
}

TEST(SceneValidation, AFileNameTheFileSystemRefusesIsNotFound) {
  // Found by the scene fuzzer: std::filesystem::exists threw on a 5,000-character name.
  const std::string name(5000, 'x');
  expect_input_error([&] { (void)parse(kBody + "[[collider]]\ntype = \"mesh\"\nfile = \"" + name + "\"\n"); },
                     {"collider[0].file", "not found"});
  expect_input_error([&] { (void)parse("[[body]]\nmesh = { file = \"" + name + ".obj\" }\n"); },
                     {"body[0].mesh.file", "not found"});
  expect_input_error([&] { (void)load_scene(name); }, {"no such scene file"});
}

TEST(SceneValidation, MeshCollidersNeedAFile) {
  expect_input_error([] { (void)parse(kBody + "[[collider]]\ntype = \"mesh\"\n"); }, {"collider[0].file", "missing"});
  expect_input_error([] { (void)parse(kBody + "[[collider]]\ntype = \"mesh\"\nfile = \"nope.obj\"\n"); },
                     {"nope.obj", "not found"});
}
}  // namespace
}  // namespace softlab

namespace softlab {
namespace {

// The comment text of a TOML line (after the first '#' outside a string), trimmed; "" if none.
std::string comment_of(const std::string& line, std::size_t from = 0) {
  bool quoted = false;
  for (std::size_t k = from; k < line.size(); ++k) {
    if (line[k] == '"') quoted = !quoted;
    if (line[k] == '#' && !quoted) {
      const std::size_t start = line.find_first_not_of(' ', k + 1);
      return start == std::string::npos ? "" : line.substr(start);
    }
  }
  return "";
}

TEST(Schema, DefaultTomlCommentsAreTheSchemasOwn) {
  const std::string text = test::read_text(std::string(SOFTLAB_SOURCE_DIR) + "/data/scenes/default.toml");
  std::istringstream in(text);
  std::string section, line;
  int keys = 0;
  for (int number = 1; std::getline(in, line); ++number) {
    const std::string where = "default.toml:" + std::to_string(number) + ": " + line;
    std::string code = line;
    if (code.rfind("# ", 0) == 0 && code.find(" = ") != std::string::npos)
      code = code.substr(2);  // a key left out
    else if (code.empty() || code[0] == '#')
      continue;
    std::string path;
    if (code[0] == '[') {
      section = code.substr(code.find_first_not_of('['), code.find(']') - code.find_first_not_of('['));
      path = section;
    } else {
      const std::string key = code.substr(0, code.find(' '));
      path = section.empty() ? key : section + "." + key;
    }
    const KeyInfo* k = try_scene_key(path);
    ASSERT_NE(k, nullptr) << where << " (no such key in the schema)";
    EXPECT_EQ(comment_of(code, code[0] == '[' ? code.find(']') : code.find(" = ")), key_comment(*k)) << where;
    ++keys;
  }
  EXPECT_GE(keys, 35);
}

TEST(Schema, EveryKeyIsReadAndItsShortNameReachesIt) {
  for (const KeyInfo& k : scene_keys()) {
    EXPECT_FALSE(k.doc.empty()) << k.path;
    if (k.short_name.empty()) continue;
    EXPECT_EQ(expand_short_key(k.short_name), k.path);
    EXPECT_NE(short_key_names().find(std::string(k.short_name)), std::string::npos) << k.short_name;
  }
  // The defaults a listing shows are the code's: a scene without the key gets that value.
  const Scene s = parse_scene("[[body]]\nmesh = { generator = \"icosphere\" }\n", "s.toml", ".");
  EXPECT_EQ(try_scene_key("simulation.dt")->default_text, "0.001");
  EXPECT_EQ(s.dt, 0.001);
  EXPECT_EQ(try_scene_key("body.spring.ks")->default_text, "100");
  EXPECT_EQ(s.bodies[0].ks, 100.0);
  EXPECT_EQ(try_scene_key("simulation.backend")->default_text, "\"" + s.backend.str() + "\"");
}

TEST(SceneValidation, BackendNamesAreCheckedWhenTheSceneIsRead) {
  // Even with β = 0, where the SPH backend is never built: a typo is refused with its line.
  const std::string body = "[[body]]\nmesh = { generator = \"icosphere\" }\n";
  test::expect_input_error([&] { (void)parse_scene("[simulation]\nbackend = \"gird\"\n" + body, "s.toml", "."); },
                           {"s.toml:2:", "simulation.backend", "unknown neighbour-search backend 'gird'", "grid"});
  test::expect_input_error([&] { (void)parse_scene("[simulation]\ncontact_backend = \"kd\"\n" + body, "s.toml", "."); },
                           {"s.toml:2:", "simulation.contact_backend", "'kd'", "dynamic_grid"});
  test::expect_input_error(
      [&] {
        (void)parse_scene(body, "s.toml", ".", std::vector<Override>{{"backend", "x"}});
      },
      {"simulation.backend", "'x'", "(with backend=x)"});
}

TEST(SceneValidation, AChosenNameHoldsItsTableEntry) {
  // The scene keeps the entry itself: what reads it later makes the product without a lookup.
  Scene s;
  s.integrator = "rk4";
  EXPECT_EQ(&*s.integrator, &find_integrator("rk4"));
  test::expect_input_error([&] { s.integrator = "verlet"; }, {"unknown integrator 'verlet'", "backward_euler"});
  EXPECT_EQ(s.integrator, "rk4");  // a refused name leaves the choice as it was
  const Scene read =
      parse_scene("[simulation]\nbackend = \"grid\"\n[[body]]\nmesh = { generator = \"icosphere\" }\n", "s.toml", ".");
  EXPECT_EQ(&*read.backend, &neighbors::find_backend("grid"));
  EXPECT_EQ(read.backend->make<double>({})->name(), "grid");
}

TEST(SceneValidation, ColliderKeysOfAnotherTypeAreRefused) {
  const std::string body = "[[body]]\nmesh = { generator = \"icosphere\" }\n";
  test::expect_input_error(
      [&] { (void)parse_scene(body + "[[collider]]\ntype = \"sphere\"\nnormal = [0, 1, 0]\n", "s.toml", "."); },
      {"s.toml:5:", "collider[0].normal", "unknown key"});
}

}  // namespace
}  // namespace softlab
