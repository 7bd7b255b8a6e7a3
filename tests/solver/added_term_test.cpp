// SPDX-License-Identifier: MIT
// A force term registered from a program's own code (solver/forces/added_term.hpp) joins eq. 3.1:
// a body that names it computes it, weighted by ε, timed in its phase and measured in the budget;
// a name nobody registered is refused by the scene reader, by key.
#include "solver/forces/added_term.hpp"
#include "scene/scene_text.hpp"
#include "solver/forces/term_call.hpp"
#include "solver/scene/library.hpp"
#include "solver/world/force_budget.hpp"
#include "solver/world/world.hpp"
#include "test_util.hpp"

namespace softlab {
namespace {

// ε m g upward at every point: with ε = 1 it holds the body against gravity (δ = 1).
template <class Real>
void lift(const TermCall<Real>& c) {
  const Vec3<Real> up = -c.weight * c.body.point_mass() * c.gravity;
  for (Vec3<Real>& f : c.f) f += up;
}

const RegisterForceTerm lift_term("lift", "m g upward at every point (a test's own term)", lift<float>, lift<double>);

template <class Real>
double fall_after(double epsilon, const std::string& term, int steps) {
  BodySpec spec = springs_only(100.0, 0.0, 1.0);
  spec.weights.delta = 1.0;
  spec.weights.epsilon = epsilon;
  spec.added_term = term;
  Scene scene = icosphere_scene(1, 0.1, spec);
  scene.dt = 1e-3;
  World<Real> w(scene);
  const double y0 = static_cast<double>(w.bodies()[0].x[0].y());
  for (int n = 0; n < steps; ++n) w.step();
  if (!term.empty() && epsilon > 0) {
    EXPECT_GT(w.frame_times()[Phase::added], 0.0) << "the added term is not timed in its phase";
  }
  return y0 - static_cast<double>(w.bodies()[0].x[0].y());
}

TEST(AddedTerm, JoinsEquationThreeOneWeightedByEpsilon) {
  const int steps = 400;
  const double t = steps * 1e-3, g = 9.81, first_order = g * 1e-3 * t;
  EXPECT_NEAR(fall_after<double>(0.0, "", steps), 0.5 * g * t * t, first_order);       // no term: free fall
  EXPECT_EQ(fall_after<double>(1.0, "lift", steps), 0.0);                              // held, exactly
  EXPECT_NEAR(fall_after<double>(0.5, "lift", steps), 0.25 * g * t * t, first_order);  // half of g left
  EXPECT_NEAR(fall_after<float>(0.5, "lift", steps), 0.25 * g * t * t, 2 * first_order);
  EXPECT_NEAR(fall_after<double>(0.0, "lift", steps), 0.5 * g * t * t, first_order);  // ε = 0: not computed
}

TEST(AddedTerm, TheBudgetMeasuresItsShare) {
  BodySpec spec = springs_only(100.0, 0.0, 1.0);
  spec.added_term = "lift";
  spec.weights.epsilon = 0.5;
  spec.weights.delta = 1.0;
  Scene scene = icosphere_scene(1, 0.1, spec);
  World<double> w(scene);
  ForceBudget<double> budget(w);
  w.step();
  budget.measure(w);
  const std::size_t added = term_index("added"), gravity = term_index("gravity");
  ASSERT_LT(added, kForceTermCount);
  const TermStats &lifted = budget.stats(0, added), &pulled = budget.stats(0, gravity);
  EXPECT_GT(pulled.rms, 0.0);
  EXPECT_NEAR(lifted.rms, 0.5 * pulled.rms, 1e-12 * pulled.rms);
  EXPECT_NEAR((lifted.net + 0.5 * pulled.net).norm(), 0.0, 1e-12 * pulled.net.norm());
}

TEST(AddedTerm, AnUnregisteredNameIsRefusedByKeyListingTheRegisteredOnes) {
  test::expect_input_error([] { (void)test::parse(test::kBody + "added_term = \"drag\"\n"); },
                           {"s.toml", "added_term", "unknown force term 'drag'", "lift"});
  test::expect_input_error([] { (void)test::parse(test::kBody + "weights = { epsilon = -1 }\n"); }, {"epsilon"});
  EXPECT_EQ(test::parse(test::kBody + "added_term = \"lift\"\n").bodies[0].added_term, "lift");
  EXPECT_THROW((void)add_force_term({"lift", "again", lift<float>, lift<double>}), InternalError);
}

}  // namespace
}  // namespace softlab
