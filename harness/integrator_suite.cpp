// SPDX-License-Identifier: MIT
// Every integrator in the table meets the checks any time-stepping scheme of this model must:
//   * free fall from rest follows ½ g t², to first order in the step (and falls: a scheme that
//     lags must not freeze the body);
//   * two points on a spring swing at the analytic period 2π √(μ / k_s);
//   * internal forces alone keep the total momentum: to rounding in a scheme without an
//     iterative solve, to the solve's tolerance in one with it, and within 1 % in the seed's two
//     lagged schemes (eqs. 3.70 and 3.74 divide each point's Δv by a term of its own valence,
//     so equal and opposite spring forces do not give equal and opposite Δv; measured here
//     3e-6 and 1e-3 of the speeds' sum over 0.2 s);
//   * 1 and 2 threads give the same state, bit for bit.
// The suite is instantiated over the table when the tests start (InitGoogleTest), so it sees the
// integrators a program registers.
#include "harness/suites.hpp"
#include "harness/table_params.hpp"
#include "run/thread_limit.hpp"
#include "solver/forces/spring_force.hpp"
#include "solver/integrators/integrator.hpp"
#include "solver/scene/library.hpp"
#include "solver/world/make_body.hpp"
#include "solver/world/world.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace softlab::harness {
namespace {

class Integrator : public ::testing::TestWithParam<std::string_view> {};

TEST_P(Integrator, IsListedAndMakesItselfInBothPrecisions) {
  const IntegratorInfo& info = find_integrator(GetParam());
  EXPECT_EQ(make_integrator<float>(info.name)->name(), info.name);
  EXPECT_EQ(make_integrator<double>(info.name)->name(), info.name);
  EXPECT_FALSE(info.doc.empty()) << info.name << " has no description";
}

TEST_P(Integrator, FallsAsHalfGTSquared) {
  BodySpec spec = springs_only(100.0, 0.0, 1.0);
  spec.weights.delta = 1.0;
  spec.translate = {0, 10, 0};
  Scene scene = icosphere_scene(1, 0.1, spec);
  scene.dt = 1e-3;
  scene.integrator = std::string(GetParam());
  World<double> w(scene);
  const double y0 = w.bodies()[0].x[0].y(), g = 9.81;
  const int steps = 500;
  for (int n = 0; n < steps; ++n) w.step();
  const double t = steps * scene.dt;
  // A first-order scheme is off by ½ g h t (explicit and symplectic Euler, on either side); twice
  // that is the bound, and the velocity within g h of −g t.
  EXPECT_NEAR(w.bodies()[0].x[0].y(), y0 - 0.5 * g * t * t, g * scene.dt * t) << GetParam();
  EXPECT_NEAR(w.bodies()[0].v[0].y(), -g * t, g * scene.dt * 1.01) << GetParam();
}

TEST_P(Integrator, SwingsAtTheSpringsPeriod) {
  // Two points of mass m on one spring, stretched by 0.1 and released: μ ẍ = −k_s x, μ = m/2.
  const double ks = 100.0, m = 1.0, dt = 1e-4;
  SoftBody<double> body =
      make_spring_body<double>(springs_only(ks, 0.0, 2 * m), {{0, 0, 0}, {1, 0, 0}}, {{0, 1}}, "brute");
  body.x[1].x() += 0.1;
  const auto integ = make_integrator<double>(GetParam());
  const bool springs_in_eval = !integ->owns_springs();
  const ForceEval<double> eval = [&](std::span<const Vec3d> x, std::span<const Vec3d> v, std::span<Vec3d> f) {
    std::fill(f.begin(), f.end(), Vec3d::Zero());
    if (springs_in_eval) accumulate_spring_forces<double>(body, x, v, 1.0, dt, f);
  };
  std::vector<double> crossings;  // upward zero crossings of the extension, interpolated
  double prev = (body.x[1] - body.x[0]).norm() - 1.0;
  for (int n = 1; n <= 20000; ++n) {
    integ->advance(body, dt, eval);
    const double e = (body.x[1] - body.x[0]).norm() - 1.0;
    if (prev < 0 && e >= 0) crossings.push_back(dt * (n - 1 + prev / (prev - e)));
    prev = e;
  }
  const double period = 2 * std::numbers::pi / std::sqrt(ks / (m / 2));  // 0.444 s
  ASSERT_GE(crossings.size(), 3u) << GetParam() << ": the spring does not swing";
  const double measured = (crossings.back() - crossings.front()) / static_cast<double>(crossings.size() - 1);
  EXPECT_NEAR(measured, period, 0.02 * period) << GetParam();
}

TEST_P(Integrator, InternalForcesKeepTheMomentum) {
  BodySpec spec = springs_only(200.0, 0.5, 1.0);
  Scene scene = one_body_scene("momentum", spec);
  scene.bodies[0].mesh.generator = "icosphere";
  scene.bodies[0].mesh.subdivisions = 2;
  scene.bodies[0].mesh.radius = 0.1;
  scene.dt = 1e-3;
  scene.integrator = std::string(GetParam());
  World<double> w(scene);
  std::mt19937 rng(7);
  std::normal_distribution<double> u(0.0, 0.2);
  Vec3d before = Vec3d::Zero();
  double scale = 0;
  for (Vec3d& v : w.bodies()[0].v) {
    v = Vec3d(u(rng) + 0.1, u(rng), u(rng));
    before += v;
    scale += v.norm();
  }
  int iterations = 0;
  for (int n = 0; n < 200; ++n) {
    w.step();
    iterations += static_cast<int>(w.stats()[Measure::solver_iterations]);
  }
  Vec3d after = Vec3d::Zero();
  for (const Vec3d& v : w.bodies()[0].v) after += v;
  const bool lagged = GetParam() == "kang_desbrun" || GetParam() == "simplified_implicit";
  const double tolerance = lagged ? 1e-2 : iterations > 0 ? 1e-5 : 1e-9;
  EXPECT_LE((after - before).norm(), tolerance * scale)
      << GetParam() << ": momentum " << before.transpose() << " became " << after.transpose();
}

TEST_P(Integrator, OneAndTwoThreadsGiveTheSameState) {
  // 2,562 points: more than one block of the parallel passes, with SPH on the grid backend.
  Scene scene = default_scene_as_icosphere(4);
  scene.integrator = std::string(GetParam());
  std::uint64_t hash[2] = {};
  for (int threads : {1, 2}) {
    const ThreadLimit limit(threads);
    World<double> w(scene);
    for (int n = 0; n < 10; ++n) w.step();
    hash[threads - 1] = w.state_hash();
  }
  EXPECT_EQ(hash[0], hash[1]) << GetParam();
}

// Every integrator of the table, by name, read when the tests start: one added to the table, or
// registered by a project's own code (RegisterIntegrator), is tested here.
INSTANTIATE_TEST_SUITE_P(All, Integrator, ::testing::ValuesIn(entry_names(integrators())), entry_param_name);

}  // namespace

void link_integrator_suite() {}

}  // namespace softlab::harness
