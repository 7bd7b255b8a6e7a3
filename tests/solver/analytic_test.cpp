// SPDX-License-Identifier: MIT
// The solver against analytic answers, each with its tolerance stated.
#include "solver/forces/pressure_force.hpp"
#include "solver/forces/spring_force.hpp"
#include "solver/integrators/integrator.hpp"
#include "solver/scene/library.hpp"
#include "solver/world/world.hpp"
#include "test_util.hpp"

#include <cmath>
#include <numbers>

namespace softlab {
namespace {

// Two points of mass m joined by one spring, stretched by `stretch` and released.
// Relative motion: μ ẍ = −k_s x − k_d ẋ with μ = m/2.
struct SpringPair {
  SoftBody<double> body;
  std::unique_ptr<Integrator<double>> integ;
  ForceEval<double> eval;

  SpringPair(double ks, double kd, double point_mass, double stretch, std::string kind)
      : body(make_spring_body<double>(springs_only(ks, kd, 2 * point_mass), {{0, 0, 0}, {1, 0, 0}}, {{0, 1}}, "brute")),
        integ(make_integrator<double>(kind)) {
    body.x[1].x() += stretch;
    eval = [this](std::span<const Vec3d> x, std::span<const Vec3d> v, std::span<Vec3d> f) {
      std::fill(f.begin(), f.end(), Vec3d::Zero());
      accumulate_spring_forces<double>(body, x, v, 1.0, 1e-4, f);
    };
  }
  double extension() const { return (body.x[1] - body.x[0]).norm() - 1.0; }
  void step(double dt) { integ->advance(body, dt, eval); }
};

// Times of the upward zero crossings of the extension, linearly interpolated.
std::vector<double> upward_crossings(SpringPair& s, double dt, int steps) {
  std::vector<double> t;
  double prev = s.extension();
  for (int n = 1; n <= steps; ++n) {
    s.step(dt);
    const double e = s.extension();
    if (prev < 0 && e >= 0) t.push_back(dt * (n - 1 + prev / (prev - e)));
    prev = e;
  }
  return t;
}

TEST(Analytic, SpringPeriodWithinOnePercentWithSymplecticEuler) {
  const double ks = 100.0, m = 1.0;
  const double period = 2 * std::numbers::pi / std::sqrt(ks / (m / 2));  // 0.444 s
  SpringPair s(ks, 0.0, m, 0.1, "symplectic_euler");
  const auto t = upward_crossings(s, 1e-4, 20000);
  ASSERT_GE(t.size(), 3u);
  const double measured = (t.back() - t.front()) / static_cast<double>(t.size() - 1);
  EXPECT_NEAR(measured, period, 0.01 * period);
}

TEST(Analytic, SpringDampingRatioFromTheLogarithmicDecrement) {
  // Axial damping: ζ = k_d / (2 √(k_s μ)). Successive peaks shrink by exp(−2πζ/√(1−ζ²)).
  const double ks = 100.0, m = 1.0, kd = 1.0;
  const double zeta = kd / (2 * std::sqrt(ks * m / 2));  // 0.0707
  SpringPair s(ks, kd, m, 0.1, "rk4");
  std::vector<double> peaks;
  double a = s.extension(), b = a;
  for (int n = 0; n < 40000 && peaks.size() < 4; ++n) {
    s.step(1e-4);
    const double c = s.extension();
    if (b > a && b > c) peaks.push_back(b);
    a = b;
    b = c;
  }
  ASSERT_GE(peaks.size(), 3u);
  const double decrement = std::log(peaks[0] / peaks[2]) / 2;
  const double measured = decrement / std::sqrt(4 * std::numbers::pi * std::numbers::pi + decrement * decrement);
  EXPECT_NEAR(measured, zeta, 0.01 * zeta);
}

TEST(Analytic, FreeFallMatchesHalfGTSquared) {
  BodySpec spec = springs_only(0.0, 0.0, 1.0);
  spec.weights.delta = 1.0;
  spec.translate = {0, 10, 0};
  for (std::string kind : {"symplectic_euler", "rk4", "forward_euler"}) {
    Scene scene = icosphere_scene(1, 0.1, spec);
    scene.dt = 1e-3;
    scene.integrator = kind;
    World<double> w(scene);
    const double y0 = w.bodies()[0].x[0].y();
    const int steps = 500;
    for (int n = 0; n < steps; ++n) w.step();
    const double t = steps * scene.dt, g = 9.81;
    const double y = w.bodies()[0].x[0].y();
    const double exact = y0 - 0.5 * g * t * t;
    if (kind == "rk4") {
      EXPECT_NEAR(y, exact, 1e-9) << kind;  // exact for constant acceleration
    } else {
      // First-order schemes: y_n = y0 − g h² n(n ± 1)/2, off by ½ g h t from the exact curve.
      const double sign = kind == "symplectic_euler" ? 1.0 : -1.0;
      EXPECT_NEAR(y, y0 - g * scene.dt * scene.dt * steps * (steps + sign) / 2, 1e-9) << kind;
      EXPECT_NEAR(y, exact, 0.5 * g * scene.dt * t * 1.0001) << kind;
    }
  }
}

TEST(Analytic, PressurisedSphereSettlesAtTheIdealGasEquilibriumRadius) {
  // Scaling the rest shape by s stretches every spring by (s − 1) l0 and multiplies the volume
  // by s³. The energy ½ k_s (s − 1)² Σ l0² − N ln(s³ V0) is stationary where
  //   s (s − 1) = 3 N / (k_s Σ l0²).
  const double ks = 200.0, radius = 0.1;
  BodySpec spec = springs_only(ks, 0.05, 0.05);
  spec.weights.gamma = 1.0;
  Scene scene = icosphere_scene(3, radius, spec);
  scene.integrator = "backward_euler";  // implicit damping settles it quickly
  scene.dt = 1e-3;
  // Choose N for s = 1.1.
  {
    World<double> probe(scene);
    double sum_l2 = 0;
    for (double l : probe.bodies()[0].rest_length()) sum_l2 += l * l;
    scene.bodies[0].pressure_n = 1.1 * 0.1 * ks * sum_l2 / 3.0;
  }
  World<double> w(scene);
  auto& b = w.bodies()[0];
  const double v0 = b.rest_volume();
  for (int n = 0; n < 600; ++n) w.step();
  const double s = std::cbrt(enclosed_volume<double>(b.x, b.triangles()) / v0);
  EXPECT_NEAR(s, 1.1, 0.005 * 1.1);                     // the icosphere is not perfectly uniform: 0.14 % seen
  EXPECT_LT(w.stats()[Measure::kinetic_energy], 1e-8);  // it has settled
}

}  // namespace
}  // namespace softlab
