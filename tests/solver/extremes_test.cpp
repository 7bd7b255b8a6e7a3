// SPDX-License-Identifier: MIT
// The solver at the extremes: every case either runs stably or stops through the blow-up
// detector with its message — never a crash, a hang, or a non-finite number in the CSV.
#include "core/errors.hpp"
#include "run/runner.hpp"
#include "solver/scene/library.hpp"
#include "solver/world/world.hpp"
#include "test_util.hpp"

#include <fstream>
#include <sstream>

namespace softlab {
namespace {

// Runs `scene` through the runner with a CSV; checks the CSV holds one finite row per finished
// frame and returns the result.
RunResult run_checked(const Scene& scene, int frames) {
  const test::TempDir dir;
  RunOptions o;
  o.frames = frames;
  o.csv = dir.path() / "run.csv";
  o.progress = false;
  o.stop_on_signal = false;
  std::ostringstream log;
  const RunResult r = run_scene(scene, o, log);
  const std::string csv = test::read_text(o.csv);
  for (const char* bad : {"nan", "inf", "NaN", "Inf"}) EXPECT_EQ(csv.find(bad), std::string::npos) << csv;
  const auto rows = std::count(csv.begin(), csv.end(), '\n');
  EXPECT_EQ(rows, 2 + r.frames_done);  // header, frame 0, one per finished frame
  if (r.failed) {
    EXPECT_NE(r.error.find("frame"), std::string::npos) << r.error;
    EXPECT_NE(r.error.find("body"), std::string::npos) << r.error;
  } else {
    EXPECT_EQ(r.frames_done, frames);
  }
  return r;
}

Scene blob(double ks, double dt, std::string kind) {
  BodySpec spec = springs_only(ks, 0.05, 1.0);
  spec.weights = {1.0, 0.5, 1.0, 1.0};
  spec.pressure_n = 2.0;
  spec.sph_h = 0.15;
  spec.sph_k = 0.1;
  Scene s = icosphere_scene(2, 0.5, spec);
  s.bodies[0].translate = {0, 0.6, 0};
  s.colliders.push_back(ColliderSpec{});
  s.dt = dt;
  s.integrator = kind;
  s.max_speed = 50;
  return s;
}

TEST(Extremes, StiffnessUpToOneBillion) {
  for (double ks : {1e7, 1e9}) {
    // Far beyond the explicit limit: the detector stops it at once, naming the point.
    const RunResult e = run_checked(blob(ks, 5e-4, "symplectic_euler"), 50);
    EXPECT_TRUE(e.failed) << ks;
    EXPECT_NE(e.error.find("point"), std::string::npos) << e.error;
    // The linearised implicit scheme runs it, and so do the large-step schemes at 100× the step.
    const RunResult i = run_checked(blob(ks, 5e-4, "backward_euler"), 50);
    EXPECT_FALSE(i.failed) << ks << ": " << i.error;
    for (const char* kind : {"xpbd", "fast_mass_spring"}) {
      const RunResult large = run_checked(blob(ks, 0.05, kind), 20);
      EXPECT_FALSE(large.failed) << kind << " at k_s " << ks << ": " << large.error;
    }
  }
}

TEST(Extremes, TimeStepOfATenthOfASecondWithEveryIntegrator) {
  for (const std::string& kind : integrator_names()) {
    const RunResult r = run_checked(blob(50, 0.1, kind), 30);
    SCOPED_TRACE(std::string(kind) + (r.failed ? ": " + r.error : ": ran"));
    if (kind == "backward_euler" || kind == "xpbd" || kind == "fast_mass_spring") {
      EXPECT_FALSE(r.failed);
    }
  }
}

TEST(Extremes, MassesSpanningSixOrdersOfMagnitude) {
  // A 1 g body and a 1 t body with stiffness and gas scaled by their mass: the same
  // accelerations, so the two must move alike to rounding, side by side in one scene.
  Scene s = blob(100, 5e-4, "symplectic_euler");
  BodySpec& light = s.bodies[0];
  light.weights.beta = 0;  // SPH forces do not scale linearly with mass
  light.name = "light";
  light.mass = 1e-3;
  light.ks = 0.1;
  light.pressure_n = 2e-3;
  light.kd = 5e-5;
  BodySpec heavy = light;
  heavy.name = "heavy";
  heavy.mass = 1e3;
  heavy.ks = 1e5;
  heavy.pressure_n = 2e3;
  heavy.kd = 50;
  heavy.translate = {2, 0.6, 0};
  s.bodies.push_back(heavy);
  EXPECT_FALSE(run_checked(s, 200).failed);
  World<double> w(s);
  for (int n = 0; n < 200; ++n) w.step();
  const auto& a = w.bodies()[0];
  const auto& b = w.bodies()[1];
  double worst = 0;
  for (std::size_t i = 0; i < a.size(); ++i) worst = std::max(worst, (b.x[i] - Vec3d(2, 0, 0) - a.x[i]).norm());
  EXPECT_LT(worst, 1e-9);
  EXPECT_LT(w.stats()[Measure::com_y], 0.6 - 0.04);  // they fell: ½ g t² = 4.9 cm in 0.1 s
}

TEST(Extremes, ABodyOfOnePoint) {
  // As a mesh it has no triangle, hence no surface: refused, naming the file.
  const test::TempDir dir;
  BodySpec spec = springs_only(10, 0, 1);
  spec.name = "dot";
  spec.mesh.file = dir.file("dot.obj", "v 0 1 0\n");
  Scene s;
  s.bodies.push_back(spec);
  test::expect_input_error([&] { World<double> w(s); }, {"dot.obj", "no faces"});
  // As a particle it falls freely.
  std::vector<SoftBody<double>> bodies;
  spec.weights = {1.0, 1.0, 0.0, 1.0};
  bodies.push_back(make_spring_body<double>(spec, {{0, 1, 0}}, {}, "grid"));
  s.dt = 1e-3;
  World<double> w(s, std::move(bodies));
  for (int n = 0; n < 100; ++n) w.step();
  EXPECT_NEAR(w.bodies()[0].x[0].y(), 1.0 - 0.5 * 9.81 * 0.1 * 0.1, 1e-2);
}

TEST(Extremes, CoincidentPointsAndZeroLengthSprings) {
  // A closed mesh whose two points sit on one spot: the spring between them has rest length 0
  // and no direction, and SPH sees a neighbour at distance 0.
  Scene s = blob(100, 5e-4, "symplectic_euler");
  Mesh m = build_mesh(s.bodies[0].mesh, 1.0, s.bodies[0].translate);
  m.points[1] = m.points[0];
  std::vector<SoftBody<double>> bodies;
  bodies.push_back(make_soft_body<double>(s.bodies[0], m, "grid"));
  World<double> w(s, std::move(bodies));
  for (int n = 0; n < 400; ++n) w.step();  // throws on a blow-up
  const auto& b = w.bodies()[0];
  for (std::size_t i = 0; i < b.size(); ++i) ASSERT_TRUE(b.x[i].allFinite()) << i;
}

TEST(Extremes, AFlatBodyWithPressureIsRefusedWithItsMessage) {
  // An open sheet with gas is refused as open; closed by its boundary cap (close_holes) it
  // encloses nothing: P = N / V is undefined from the start, so the scene is refused before it
  // runs, naming the body.
  BodySpec spec = springs_only(10, 0.1, 1);
  spec.name = "sheet";
  spec.weights.gamma = 1;
  spec.pressure_n = 1;
  spec.mesh.generator = "floor";
  spec.mesh.divisions = 4;
  Scene s;
  s.bodies.push_back(spec);
  test::expect_input_error([&] { World<double> w(s); }, {"body 'sheet'", "open", "mesh.close_holes = true"});
  s.bodies[0].mesh.close_holes = true;
  test::expect_input_error([&] { World<double> w(s); }, {"body 'sheet'", "flat", "volume 0"});
  // A body that goes flat while running stops with the message, keeping its rows.
  Scene squashed = blob(50, 5e-4, "symplectic_euler");
  squashed.bodies[0].weights = {1.0, 0.0, 1.0, 0.0};
  squashed.bodies[0].scale = 1.0;
  squashed.bodies[0].velocity = {0, 0, 0};
  World<double> w(squashed);
  for (auto& p : w.bodies()[0].x) p.y() = 0.6;  // every point on one plane: V = 0
  try {
    w.step();
    FAIL() << "a flat body with pressure ran";
  } catch (const SimulationError& e) {
    EXPECT_NE(std::string(e.what()).find("stopped at frame 1"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("(flat or inside-out body)"), std::string::npos) << e.what();
  }
}

// simulation.min_volume: a body that loses more than its share of volume stops the run as a
// collapse, with the frame and the body; 0 (the default) never does.
TEST(Extremes, ACollapseBelowMinVolumeStopsTheRunAndSaysWhere) {
  Scene s = blob(50, 5e-4, "symplectic_euler");
  s.bodies[0].pressure_n = 0;  // no gas: the blob crumples on the floor
  s.bodies[0].weights.beta = 0;
  const RunResult free = run_checked(s, 1200);
  ASSERT_FALSE(free.failed) << free.error;
  World<double> probe(s);
  for (int f = 0; f < 1200; ++f) probe.advance_frame();
  const double end = probe.stats()[Measure::enclosed_volume] / double(probe.bodies()[0].rest_volume());
  ASSERT_LT(end, 0.9) << "the blob must lose volume for the test to mean anything";
  s.min_volume = 0.5 * (1.0 + end);  // between where it ends and where it starts
  const RunResult stopped = run_checked(s, 1200);
  EXPECT_TRUE(stopped.failed);
  EXPECT_LT(stopped.frames_done, 1200);
  EXPECT_NE(stopped.error.find("collapse at frame " + std::to_string(stopped.frames_done + 1)), std::string::npos)
      << stopped.error;
  EXPECT_NE(stopped.error.find("simulation.min_volume"), std::string::npos) << stopped.error;
}

TEST(Extremes, SphWithNoNeighboursInRangeChangesNothing) {
  Scene with = blob(100, 5e-4, "symplectic_euler");
  with.bodies[0].sph_h = 1e-4;  // far below the point spacing: every point is alone
  Scene without = with;
  without.bodies[0].weights.beta = 0;
  World<double> a(with), b(without);
  for (int n = 0; n < 200; ++n) {
    a.step();
    b.step();
  }
  EXPECT_EQ(a.state_hash(), b.state_hash());  // ρ = ρ0 for every point: no SPH force at all
  EXPECT_TRUE(a.bodies()[0].neighbors.items.empty());
}

}  // namespace
}  // namespace softlab
