// SPDX-License-Identifier: MIT
// The force budget (solver/world/force_budget.hpp): a term with weight zero is zero, the internal
// terms net to zero (Newton's third law), a body resting on a floor is held by it as statics
// says, and measuring never changes the trajectory.
#include "solver/world/force_budget.hpp"
#include "solver/scene/builtin_scenes.hpp"
#include "test_util.hpp"

namespace softlab {
namespace {

TEST(ForceBudget, ATermWithWeightZeroIsZeroAndTheOthersAreNot) {
  for (const bool on : {false, true}) {
    Scene scene = load_scene("default");
    scene.bodies[0].weights.beta = on ? 1.0 : 0.0;
    scene.bodies[0].weights.gamma = on ? 1.0 : 0.0;
    World<double> w(scene);
    ForceBudget<double> budget(w);
    for (int k = 0; k < 30; ++k) w.advance_frame();
    budget.measure(w);
    for (std::size_t t : {term_index("fluid"), term_index("volume")}) {
      const double rms = budget.stats(0, t).rms;
      if (on)
        EXPECT_GT(rms, 0) << kForceTerms[t].name;
      else
        EXPECT_EQ(rms, 0) << kForceTerms[t].name;
    }
    EXPECT_GT(budget.stats(0, term_index("body")).rms, 0);
    EXPECT_NEAR(budget.stats(0, term_index("gravity")).net.y(), -9.81 * scene.bodies[0].mass, 1e-12);
    EXPECT_EQ(budget.stats(0, term_index("collision")).rms, 0) << "still in the air";
  }
}

TEST(ForceBudget, InternalTermsNetToZero) {
  World<double> w(load_scene("default"));
  ForceBudget<double> budget(w);
  for (int k = 0; k < 40; ++k) w.advance_frame();
  budget.measure(w);
  const double n = double(w.bodies()[0].size());
  for (std::size_t t : {term_index("body"), term_index("fluid"), term_index("volume")}) {
    const TermStats& s = budget.stats(0, t);
    ASSERT_GT(s.rms, 0);
    EXPECT_LT(s.net.norm(), 1e-9 * s.rms * n) << kForceTerms[t].name;
  }
}

// A sheet lying on a floor that returns no speed: each step gravity moves every point by
// g dt² into the floor and the floor puts it back, so the floor carries the weight,
// Σ m Δv / dt = −M g, the springs stay at rest, and gravity and collision share the budget
// half and half.
TEST(ForceBudget, TheFloorCarriesTheWeightOfABodyAtRest) {
  Scene scene = load_scene("default");
  BodySpec& b = scene.bodies[0];
  b.mesh = MeshSource{};
  b.mesh.generator = "floor";
  b.mesh.divisions = 8;
  b.translate = Vec3d::Zero();
  b.weights = {1.0, 0.0, 0.0, 1.0};
  b.mass = 2.0;
  scene.colliders.at(0).restitution = 0;
  World<double> w(scene);
  ForceBudget<double> budget(w);
  for (int k = 0; k < 50; ++k) {
    w.advance_frame();
    budget.measure(w);
    const TermStats &floor = budget.stats(0, term_index("collision")), &weight = budget.stats(0, term_index("gravity"));
    ASSERT_NEAR(floor.net.y(), 9.81 * b.mass, 1e-9 * 9.81 * b.mass) << "frame " << k + 1;
    ASSERT_NEAR(weight.net.y(), -9.81 * b.mass, 1e-12);
    ASSERT_NEAR(floor.rms, weight.rms, 1e-9 * weight.rms);
    ASSERT_LT(budget.stats(0, term_index("body")).rms, 1e-9 * weight.rms);
  }
  EXPECT_EQ(w.stats()[Measure::lowest_y], 0.0);
}

TEST(ForceBudget, MeasuringLeavesTheTrajectoryAsItWas) {
  World<double> plain(load_scene("default")), measured(load_scene("default"));
  ForceBudget<double> budget(measured);
  bool touched = false;
  for (int k = 0; k < 700; ++k) {  // through the first contacts (near frame 600)
    plain.advance_frame();
    measured.advance_frame();
    budget.measure(measured);
    touched = touched || budget.stats(0, term_index("collision")).rms > 0;
  }
  EXPECT_TRUE(touched) << "no contact: the collision record was not exercised";
  EXPECT_EQ(plain.state_hash(), measured.state_hash());
}

}  // namespace
}  // namespace softlab
