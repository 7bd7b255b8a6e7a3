// SPDX-License-Identifier: MIT
#include "solver/world/world.hpp"
#include "core/errors.hpp"
#include "neighbors/neighbor_search.hpp"
#include "run/runner.hpp"
#include "solver/scene/builtin_scenes.hpp"
#include "solver/scene/library.hpp"
#include "test_util.hpp"

#include "run/thread_limit.hpp"

#include <fstream>
#include <limits>
#include <sstream>

namespace softlab {
namespace {

template <class Real>
std::uint64_t hash_after(const Scene& scene, int frames, int threads) {
  const ThreadLimit limit(threads);
  World<Real> w(scene);
  for (int f = 0; f < frames; ++f) w.advance_frame();
  return w.state_hash();
}

TEST(Determinism, OneAndTwoThreadsGiveIdenticalBits) {
  Scene scene = load_scene("default");
  for (const std::string& kind : integrator_names()) {
    scene.integrator = kind;
    const int frames = kind == "rk4" || kind == "backward_euler" ? 8 : 25;
    EXPECT_EQ(hash_after<double>(scene, frames, 1), hash_after<double>(scene, frames, 2)) << kind;
  }
  scene.integrator = "symplectic_euler";
  EXPECT_EQ(hash_after<float>(scene, 25, 1), hash_after<float>(scene, 25, 2));
  // And the same run twice gives the same bits.
  EXPECT_EQ(hash_after<double>(scene, 25, 2), hash_after<double>(scene, 25, 2));
}

// The colliders and the state check ride in the integration's last pass over the points when the
// scheme has one (symplectic and forward Euler) and nothing needs all the points between them;
// recording the collision response keeps them in passes of their own. Either way every point
// meets the same operations in the same order: the same bits, the same contacts, on 1 and 2
// threads, with contacts between bodies (space blobs) and without.
TEST(Determinism, TheCollidersAndTheCheckGiveTheSameBitsInsideTheIntegrationPass) {
  const auto run = [](const Scene& scene, int threads, bool separate) {
    const ThreadLimit limit(threads);
    World<double> w(scene);
    w.record_collision_response(separate);
    std::size_t contacts = 0;
    for (int f = 0; f < 30; ++f) {
      w.advance_frame();
      contacts += w.contacts();
    }
    return std::pair(w.state_hash(), contacts);
  };
  Scene blobs = load_scene("space_blobs");
  blobs.bodies.resize(std::min<std::size_t>(blobs.bodies.size(), 40));
  for (const std::string integrator : {"symplectic_euler", "forward_euler", "rk4"})
    for (Scene scene : {load_scene("default"), blobs}) {
      SCOPED_TRACE(integrator + " " + scene.bodies.front().name);
      scene.integrator = integrator;
      if (integrator == "forward_euler") scene.dt /= 4;  // stable for 30 frames
      ColliderSpec cut;  // a plane through the first body, which its lower half meets at once
      cut.point = scene.bodies.front().translate;
      scene.colliders.push_back(cut);
      const auto fused = run(scene, 2, false);
      EXPECT_GT(fused.second, 0u);  // the colliders were met
      EXPECT_EQ(fused, run(scene, 2, true));
      EXPECT_EQ(fused, run(scene, 1, false));
      EXPECT_EQ(fused, run(scene, 1, true));
    }
}

TEST(Determinism, DifferentRunsDiffer) {
  Scene scene = load_scene("default");
  const auto a = hash_after<double>(scene, 5, 2);
  scene.bodies[0].ks *= 1.01;
  EXPECT_NE(a, hash_after<double>(scene, 5, 2));  // the hash sees the state
}

Scene exploding_scene() {
  BodySpec spec = springs_only(1e7, 0.0, 0.01);
  spec.name = "stiff";
  spec.weights.delta = 1.0;
  spec.velocity = {0, -1, 0};
  Scene scene = icosphere_scene(2, 0.1, spec);
  scene.dt = 0.01;  // far beyond the explicit stability limit for k_s = 1e7
  scene.frames = 100;
  scene.integrator = "forward_euler";
  ColliderSpec floor;
  floor.point = {0, -0.1, 0};
  scene.colliders.push_back(floor);
  return scene;
}

TEST(BlowUp, StopsNamingFramePointAndQuantity) {
  World<double> w(exploding_scene());
  try {
    for (int f = 0; f < 100; ++f) w.advance_frame();
    ADD_FAILURE() << "expected a blow-up";
  } catch (const SimulationError& e) {
    const std::string msg = e.what();
    for (const char* part : {"blow-up at frame", "body 'stiff'", "point ", "max_speed"})
      EXPECT_NE(msg.find(part), std::string::npos) << msg;
  }
}

TEST(BlowUp, NaNIsReportedAsNotFinite) {
  BodySpec spec = springs_only(1.0, 0.0, 1.0);
  World<double> w(icosphere_scene(1, 0.1, spec));
  w.bodies()[0].v[3].x() = std::numeric_limits<double>::quiet_NaN();
  try {
    w.step();
    ADD_FAILURE() << "expected a blow-up";
  } catch (const SimulationError& e) {
    EXPECT_NE(std::string(e.what()).find("not finite"), std::string::npos) << e.what();
  }
}

// The check after each step sweeps blocks of points without a branch per point, then looks at a
// suspect block point by point. Whatever the kind of bad value and its block, the point named is
// the first bad one of the state the step left (found here point by point), and a speed just
// under max_speed is not a blow-up. The same when the check rides in the integration's pass and
// when it is a pass of its own (recording the collision response keeps it apart).
void check_names_the_first_bad_point(bool separate) {
  const double inf = std::numeric_limits<double>::infinity(), nan = std::numeric_limits<double>::quiet_NaN();
  Scene scene = icosphere_scene(4, 0.5, springs_only(1.0, 0.0, 1.0));  // 2,562 points: three blocks
  scene.gravity = Vec3d::Zero();
  scene.integrator = "symplectic_euler";
  const double max_speed = scene.max_speed;
  struct Case {
    std::size_t at;
    Vec3d v;
    const char* says;
  };
  for (const Case& c : {Case{2100, {0, 0, nan}, "position is not finite"},   // (a NaN velocity moves
                        Case{1500, {0, -inf, 0}, "position is not finite"},  //  its point there)
                        Case{7, {0, 0, max_speed * (1 + 1e-9)}, "exceeds max_speed"},
                        Case{1300, {max_speed * (1 - 1e-6), 0, 0}, nullptr}}) {
    SCOPED_TRACE(c.at);
    World<double> w(scene);
    w.record_collision_response(separate);
    SoftBody<double>& b = w.bodies()[0];
    b.v[c.at] = c.v;
    if (c.says) b.v[2500] = c.v;  // a second bad point further on
    std::string msg = "no blow-up";
    try {
      w.step();
    } catch (const SimulationError& e) {
      msg = e.what();
    }
    if (!c.says) {
      EXPECT_EQ(msg, "no blow-up");
      continue;
    }
    std::size_t first = b.size();
    for (std::size_t i = 0; i < b.size() && first == b.size(); ++i)
      if (!b.x[i].allFinite() || !b.v[i].allFinite() || !(b.v[i].norm() <= max_speed)) first = i;
    ASSERT_LT(first, b.size());
    if (c.v.allFinite()) {
      EXPECT_EQ(first, c.at);  // a finite speed touches no other point in a step
    }
    EXPECT_NE(msg.find("point " + std::to_string(b.user_point(first)) + ":"), std::string::npos) << msg;
    EXPECT_NE(msg.find(c.says), std::string::npos) << msg;
  }
}

TEST(BlowUp, TheCheckNamesTheFirstBadPointOfAnyKindInAnyBlock) {
  for (const bool separate : {false, true}) {
    SCOPED_TRACE(separate ? "a pass of its own" : "in the integration's pass");
    check_names_the_first_bad_point(separate);
  }
}

TEST(Runner, ABlownUpRunKeepsEveryRowWrittenSoFar) {
  test::TempDir dir;
  RunOptions o;
  o.csv = dir.path() / "run.csv";
  o.progress = false;
  std::ostringstream log;
  const RunResult r = run_scene(exploding_scene(), o, log);
  ASSERT_TRUE(r.failed);
  EXPECT_NE(r.error.find("blow-up"), std::string::npos);
  std::ifstream in(o.csv);
  std::string line;
  std::vector<std::string> rows;
  while (std::getline(in, line)) rows.push_back(line);
  ASSERT_EQ(rows.size(), static_cast<std::size_t>(r.frames_done) + 2);  // header + frame 0 + done
  EXPECT_EQ(rows[0], frame_csv_header());
  for (std::size_t k = 1; k < rows.size(); ++k) {
    EXPECT_EQ(rows[k].find("nan"), std::string::npos) << rows[k];
    EXPECT_EQ(rows[k].rfind(std::to_string(k - 1) + ",", 0), 0u) << rows[k];
  }
}

TEST(Runner, WritesOneRowPerFrameAndMeshFrames) {
  test::TempDir dir;
  Scene scene = load_scene("default");
  RunOptions o;
  o.frames = 6;
  o.csv = dir.path() / "d.csv";
  o.frames_dir = dir.path() / "frames";
  o.every = 3;
  o.progress = false;
  std::ostringstream log;
  const RunResult r = run_scene(scene, o, log);
  EXPECT_FALSE(r.failed) << r.error;
  EXPECT_EQ(r.frames_done, 6);
  std::ifstream in(o.csv);
  std::string line;
  int rows = 0;
  std::getline(in, line);
  const auto columns = std::count(line.begin(), line.end(), ',') + 1;
  while (std::getline(in, line)) {
    ++rows;
    EXPECT_EQ(std::count(line.begin(), line.end(), ',') + 1, columns);
  }
  EXPECT_EQ(rows, 7);
  for (const char* f : {"frame_000000_body0.obj", "frame_000003_body0.obj", "frame_000006_body0.obj"})
    EXPECT_TRUE(std::filesystem::exists(o.frames_dir / f)) << f;
  EXPECT_FALSE(std::filesystem::exists(o.frames_dir / "frame_000001_body0.obj"));
}

TEST(Collision, TheFallingSphereRestsOnTheFloor) {
  Scene scene = load_scene("default");
  World<double> w(scene);
  double lowest = 1e9;
  for (int f = 0; f < 900; ++f) {
    w.advance_frame();
    lowest = std::min(lowest, w.stats()[Measure::lowest_y]);
  }
  EXPECT_GE(lowest, -1e-12);  // never below the plane after collision handling
  EXPECT_LT(lowest, 1e-6);    // and it did reach it
  EXPECT_GT(w.stats()[Measure::contacts], 0.0);
}

}  // namespace
}  // namespace softlab

namespace softlab {
namespace {

TEST(Backends, TheSolverFollowsTheSameTrajectoryWithEveryBackend) {
  // β > 0: SPH runs on the chosen backend. Sorted, identical lists make the trajectories
  // bitwise identical.
  Scene scene = load_scene("default");
  scene.bodies[0].mesh.segments = 16;
  scene.bodies[0].mesh.rings = 15;
  scene.bodies[0].sph_h = 0.15;
  ASSERT_GT(scene.bodies[0].weights.beta, 0);
  std::uint64_t reference = 0;
  std::size_t neighbours = 0;
  for (const neighbors::BackendInfo& info : neighbors::backends()) {
    const std::string_view backend = info.name;
    scene.backend = std::string(backend);
    World<double> w(scene);
    for (int f = 0; f < 40; ++f) w.advance_frame();
    if (backend == "brute") {
      reference = w.state_hash();
      neighbours = w.bodies()[0].neighbors.items.size();
      EXPECT_GT(neighbours, 0u);
    } else {
      EXPECT_EQ(w.state_hash(), reference) << backend;
      EXPECT_EQ(w.bodies()[0].neighbors.items.size(), neighbours) << backend;
    }
  }
}

// Each state is checked once: the step's first neighbour search trusts the state the last
// step's check passed. A point changed between steps through bodies() is checked afresh, on
// every backend, and stops the run by name instead of reaching the search's cells.
TEST(Backends, APointSpoiledBetweenStepsIsCheckedAfresh) {
  Scene scene = load_scene("default");
  scene.bodies[0].mesh.segments = 16;
  scene.bodies[0].mesh.rings = 15;
  for (const neighbors::BackendInfo& info : neighbors::backends()) {
    scene.backend = info.name;
    World<double> w(scene);
    w.step();
    w.bodies()[0].x[7].y() = std::numeric_limits<double>::quiet_NaN();
    test::expect_error<SimulationError>([&] { w.step(); }, {"SPH neighbour search", "non-finite coordinate"},
                                        "a SimulationError");
  }
}

}  // namespace
}  // namespace softlab

namespace softlab {
namespace {

TEST(Determinism, EveryBuiltInSceneGivesTheSameHashForAFewHundredFrames) {
  for (const BuiltinScene& b : builtin_scenes()) {
    const Scene scene = load_scene(b.name);
    const auto one = hash_after<double>(scene, 300, 1);
    EXPECT_EQ(one, hash_after<double>(scene, 300, 2)) << b.name;
    EXPECT_EQ(one, hash_after<double>(scene, 300, 1)) << b.name << " (repeated)";
  }
}

}  // namespace
}  // namespace softlab
