// SPDX-License-Identifier: MIT
// The accuracy lab: its cases and measures behave as the theory of each integrator says.
#include "lab/cases.hpp"
#include "lab/run_util.hpp"
#include "lab/studies.hpp"
#include "test_util.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

namespace softlab::lab {
namespace {

// Position error of `kind` on the spring chain after 0.125 s, against RK4 at 2^-15 s.
double chain_error(std::string kind, double dt) {
  const Case c{"spring_chain", CaseKind::spring_chain, 0.125, {dt}, dt};
  static const std::vector<Vec3d> reference = [&] {
    World<double> w = make_case_world<double>(c, "rk4", std::ldexp(1.0, -15));
    EXPECT_FALSE(run_steps(w, steps_for(c.duration, std::ldexp(1.0, -15))).blew_up);
    return positions(w);
  }();
  World<double> w = make_case_world<double>(c, kind, dt);
  EXPECT_FALSE(run_steps(w, steps_for(c.duration, dt)).blew_up);
  return position_error(positions(w), reference).rms;
}

TEST(Lab, Rk4ErrorFallsAtFourthOrder) {
  const double ratio = chain_error("rk4", std::ldexp(1.0, -8)) / chain_error("rk4", std::ldexp(1.0, -9));
  EXPECT_GT(ratio, 12.0);  // 2^4 = 16 in the limit
  EXPECT_LT(ratio, 20.0);
}

TEST(Lab, SymplecticEulerErrorFallsAtFirstOrder) {
  const double ratio =
      chain_error("symplectic_euler", std::ldexp(1.0, -10)) / chain_error("symplectic_euler", std::ldexp(1.0, -11));
  EXPECT_GT(ratio, 1.6);  // 2 in the limit
  EXPECT_LT(ratio, 2.5);
}

TEST(Lab, MechanicalEnergyIsConservedByTheForcesThemselves) {
  // RK4 at a small step follows the exact flow closely, so the undamped, gravity-free
  // pressurised sphere must keep E = kinetic + spring − γ N ln V to high accuracy.
  Case c = error_cases(false)[1];
  World<double> w = make_case_world<double>(c, "rk4", 1e-4);
  for (auto& b : w.bodies()) b.change_settings([](auto& s) { s.spec.kd = 0; });
  const double e0 = mechanical_energy(w);
  ASSERT_FALSE(run_steps(w, 500).blew_up);
  EXPECT_NEAR(mechanical_energy(w), e0, 1e-7 * std::abs(e0));
  EXPECT_GT(w.stats()[Measure::kinetic_energy], 1e-3);  // it moved: the gas pushed it outward
}

Scene stiff_blob(double ks, std::string kind, double dt) {
  Scene s;
  BodySpec b;
  b.mesh.generator = "icosphere";
  b.mesh.subdivisions = 2;
  b.mesh.radius = 0.5;
  b.ks = ks;
  b.kd = 0.05;
  b.weights = {1.0, 0.0, 0.0, 1.0};
  b.velocity = {0.3, -1.0, 0.0};
  s.bodies.push_back(b);
  ColliderSpec floor;
  floor.point = {0, -0.5, 0};
  s.colliders.push_back(floor);
  s.dt = dt;
  s.integrator = kind;
  s.max_speed = 20;
  return s;
}

TEST(Lab, BackwardEulerStaysStableWhereSymplecticEulerBlowsUp) {
  // k_s = 1e6 N/m on 6 g points: the explicit limit is about 3e-5 s; try 1e-2 s.
  World<double> explicit_world(stiff_blob(1e6, "symplectic_euler", 1e-2));
  const Outcome e = run_steps(explicit_world, 200);
  EXPECT_TRUE(e.blew_up);
  EXPECT_NE(e.error.find("blow-up at frame"), std::string::npos) << e.error;
  World<double> implicit_world(stiff_blob(1e6, "backward_euler", 1e-2));
  EXPECT_FALSE(run_steps(implicit_world, 200).blew_up);
}

TEST(Lab, VariantsMoveTheirQuantityAsTheModelPredicts) {
  const test::TempDir dir;
  std::ostringstream log;
  variants_study({dir.path(), true}, log);
  const std::string csv = test::read_text(dir.path() / "variants.csv");
  // variant,quantity,unit,consistent,seed,...
  const auto values = [&](const std::string& variant, const std::string& quantity_start) {
    std::istringstream in(csv);
    std::string line;
    while (std::getline(in, line)) {
      if (line.rfind(variant + "," + quantity_start, 0) != 0) continue;
      std::vector<std::string> f;
      std::stringstream ls(line);
      for (std::string cell; std::getline(ls, cell, ',');) f.push_back(cell);
      return std::pair{std::stod(f.at(3)), std::stod(f.at(4))};
    }
    ADD_FAILURE() << "no row " << variant << " " << quantity_start << " in\n" << csv;
    return std::pair{0.0, 0.0};
  };
  const auto [enclosed, bbox] = values("volume_mode", "equilibrium");
  EXPECT_LT(bbox, enclosed);  // a box holds more than the body: lower pressure, smaller body
  const auto [third, full] = values("pressure_area", "equilibrium");
  EXPECT_GT(full, third);  // three times the force per corner
  const auto [axial_l, isotropic_l] = values("damping_form", "angular momentum");
  EXPECT_NEAR(axial_l, 1.0, 1e-9);  // central forces keep angular momentum
  EXPECT_LT(isotropic_l, 1.0 - 1e-4);
  const auto [axial_e, isotropic_e] = values("damping_form", "breathing energy");
  EXPECT_LT(axial_e, isotropic_e);  // isotropic k_d h is scaled down by the step
  const auto [exact_leaked, point_leaked] = values("collider_mode", "most points leaked");
  EXPECT_EQ(exact_leaked, 0.0);
  EXPECT_GT(point_leaked, 100.0);
  const auto [sym_p, seed_p] = values("sph_pressure_form", "net SPH force");
  EXPECT_LT(sym_p, 1e-12);
  EXPECT_GT(seed_p, 1e-6);  // the printed form breaks Newton's third law
  EXPECT_EQ(csv.find("nan"), std::string::npos);
}

TEST(Lab, UnknownStudyIsRefusedByName) {
  try {
    (void)find_study("stabilty");
    FAIL() << "accepted an unknown study";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown study 'stabilty'"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("stability, drift"), std::string::npos) << "names the studies";
  }
  for (const StudyInfo& s : studies()) EXPECT_EQ(&find_study(s.name), &s);
}

}  // namespace
}  // namespace softlab::lab
