// SPDX-License-Identifier: MIT
#include "core/errors.hpp"
#include "solver/forces/gravity_force.hpp"
#include "solver/forces/pressure_force.hpp"
#include "solver/forces/sph_force.hpp"
#include "solver/forces/spring_force.hpp"
#include "solver/mesh/generators.hpp"
#include "solver/scene/library.hpp"
#include "solver/world/world.hpp"
#include "test_util.hpp"

#include <random>

namespace softlab {
namespace {

// A UV sphere body with every internal force on, deformed and moving randomly.
SoftBody<double> deformed_sphere(SphPressureForm form, DampingForm damping) {
  BodySpec spec = springs_only(80.0, 0.3, 1.0);
  spec.weights = {1.0, 1.0, 1.0, 0.0};
  spec.sph_h = 0.12;
  spec.sph_k = 200.0;
  spec.sph_mu = 0.05;
  spec.sph_form = form;
  spec.damping = damping;
  spec.pressure_n = 3.0;
  SoftBody<double> b = make_soft_body<double>(spec, uv_sphere(16, 15, 0.5), "brute");
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.02);
  for (auto& x : b.x) x += Vec3d(noise(rng), noise(rng), noise(rng));
  for (auto& v : b.v) v = Vec3d(noise(rng), noise(rng), noise(rng)) * 10.0;
  return b;
}

Vec3d total(const std::vector<Vec3d>& f) {
  Vec3d s = Vec3d::Zero();
  for (const auto& v : f) s += v;
  return s;
}

double total_magnitude(const std::vector<Vec3d>& f) {
  double s = 0;
  for (const auto& v : f) s += v.norm();
  return s;
}

TEST(InternalForces, SumToZeroForEveryTermAndForm) {
  for (auto form : {SphPressureForm::symmetric, SphPressureForm::seed_difference})
    for (auto damping : {DampingForm::axial, DampingForm::isotropic}) {
      SoftBody<double> b = deformed_sphere(form, damping);
      std::vector<Vec3d> f(b.size(), Vec3d::Zero());
      accumulate_spring_forces<double>(b, b.x, b.v, 1.0, 1e-3, f);
      const Vec3d springs = total(f);
      const double springs_scale = total_magnitude(f);
      EXPECT_LT(springs.norm(), 1e-12 * springs_scale) << springs.transpose();

      std::fill(f.begin(), f.end(), Vec3d::Zero());
      find_sph_neighbors<double>(b, b.x);
      compute_sph_density<double>(b, b.x);
      accumulate_sph_forces<double>(b, b.x, b.v, 1.0, f);
      EXPECT_GT(total_magnitude(f), 0.0);
      if (form == SphPressureForm::symmetric) {
        EXPECT_LT(total(f).norm(), 1e-12 * total_magnitude(f));
      } else {
        // The printed difference form gives F_ij = F_ji (both carry L_i − L_j and ∇W changes
        // sign with r): it breaks Newton's third law, which is one reason it is not the default.
        EXPECT_GT(total(f).norm(), 1e-3 * total_magnitude(f));
      }

      std::fill(f.begin(), f.end(), Vec3d::Zero());
      accumulate_pressure_forces<double>(b, b.x, 1.0, f);
      EXPECT_LT(total(f).norm(), 1e-12 * total_magnitude(f));
    }
}

TEST(InternalForces, SpringEndsGetExactlyOppositeForces) {
  BodySpec spec = springs_only(10.0, 0.5, 2.0);
  SoftBody<double> b = make_spring_body<double>(spec, {{0, 0, 0}, {1, 0, 0}}, {{0, 1}}, "brute");
  b.x[1] = {1.3, 0.2, -0.1};
  b.v[0] = {0.1, 0.2, 0.3};
  std::vector<Vec3d> f(2, Vec3d::Zero());
  accumulate_spring_forces<double>(b, b.x, b.v, 1.0, 1e-3, f);
  EXPECT_EQ(f[0], Vec3d(-f[1]));
  EXPECT_GT(f[0].dot(b.x[1] - b.x[0]), 0.0);  // a stretched spring pulls its ends together
}

TEST(Pressure, PushesEveryPointOutward) {
  for (auto volume : {VolumeMode::enclosed, VolumeMode::bounding_box}) {
    BodySpec spec = springs_only(1.0, 0.0, 1.0);
    spec.weights.gamma = 1.0;
    spec.pressure_n = 2.0;
    spec.volume = volume;
    const SoftBody<double> b = make_soft_body<double>(spec, icosphere(2, 0.5), "brute");
    std::vector<Vec3d> f(b.size(), Vec3d::Zero());
    accumulate_pressure_forces<double>(b, b.x, 1.0, f);
    for (std::size_t i = 0; i < b.size(); ++i) EXPECT_GT(f[i].dot(b.x[i].normalized()), 0.9 * f[i].norm()) << i;
  }
}

TEST(Pressure, TotalNormalForceIsPressureTimesArea) {
  // Σ_i F_i·x̂_i ≈ P · A for a fine sphere with the area/3 rule; the seed's full-area rule
  // gives three times that.
  BodySpec spec = springs_only(1.0, 0.0, 1.0);
  spec.weights.gamma = 1.0;
  spec.pressure_n = 2.0;
  SoftBody<double> b = make_soft_body<double>(spec, icosphere(4, 1.0), "brute");
  double area = 0;
  for (const Triangle& t : b.triangles()) area += 0.5 * (b.x[t[1]] - b.x[t[0]]).cross(b.x[t[2]] - b.x[t[0]]).norm();
  const double pressure = 2.0 / enclosed_volume<double>(b.x, b.triangles());
  for (auto [mode, factor] : {std::pair{AreaMode::third, 1.0}, std::pair{AreaMode::full, 3.0}}) {
    b.change_settings([mode](auto& s) { s.spec.area = mode; });
    std::vector<Vec3d> f(b.size(), Vec3d::Zero());
    accumulate_pressure_forces<double>(b, b.x, 1.0, f);
    double normal = 0;
    for (std::size_t i = 0; i < b.size(); ++i) normal += f[i].dot(b.x[i].normalized());
    EXPECT_NEAR(normal, factor * pressure * area, 2e-3 * factor * pressure * area);
  }
}

TEST(Pressure, AFlatBodyStopsWithAClearMessage) {
  BodySpec spec = springs_only(1.0, 0.0, 1.0);
  spec.name = "flat";
  spec.weights.gamma = 1.0;
  spec.pressure_n = 1.0;
  Mesh m = icosphere(1, 1.0);
  const SoftBody<double> b = make_soft_body<double>(spec, m, "brute");
  std::vector<Vec3d> x = b.x, f(b.size(), Vec3d::Zero());
  for (auto& p : x) p.y() = 0;  // squashed flat: zero volume
  try {
    accumulate_pressure_forces<double>(b, x, 1.0, f);
    ADD_FAILURE() << "expected a SimulationError";
  } catch (const SimulationError& e) {
    EXPECT_NE(std::string(e.what()).find("body 'flat'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("volume"), std::string::npos) << e.what();
  }
}

TEST(Volumes, EnclosedAndBoundingBoxOfAUnitCubeLikeSphere) {
  const Mesh m = icosphere(3, 1.0);
  std::vector<Vec3d> x = m.points;
  EXPECT_NEAR(enclosed_volume<double>(x, m.triangles), signed_volume(m), 1e-12);
  EXPECT_NEAR(bounding_box_volume<double>(x), 8.0, 1e-9);
}

TEST(Sph, DensityIncludesTheSelfContribution) {
  BodySpec spec = springs_only(0.0, 0.0, 2.0);
  spec.weights.beta = 1.0;
  spec.sph_h = 0.5;
  spec.sph_rho0 = 0.0;
  SoftBody<double> b = make_spring_body<double>(spec, {{0, 0, 0}, {10, 0, 0}}, {}, "brute");
  find_sph_neighbors<double>(b, b.x);
  compute_sph_density<double>(b, b.x);
  const SphKernels<double> k(0.5);
  EXPECT_DOUBLE_EQ(b.density[0], 1.0 * k.w_poly6(0.0));  // isolated: only itself
  EXPECT_GT(b.density[0], 0.0);
}

TEST(Sph, DensityOfARegularLatticeMatchesItsSum) {
  // A 7×7×7 cubic lattice of spacing a; h = 1.5 a: the centre point's neighbours are the
  // offsets with |o|² ≤ 2.25 a²: 6 at a, 12 at √2 a.
  const double a = 0.1, h = 0.15;
  std::vector<Vec3d> pts;
  for (int i = -3; i <= 3; ++i)
    for (int j = -3; j <= 3; ++j)
      for (int k = -3; k <= 3; ++k) pts.push_back(a * Vec3d(i, j, k));
  BodySpec spec = springs_only(0.0, 0.0, 343.0);  // 1 kg per point
  spec.weights.beta = 1.0;
  spec.sph_h = h;
  spec.sph_rho0 = 0.0;
  SoftBody<double> b = make_spring_body<double>(spec, pts, {}, "brute");
  find_sph_neighbors<double>(b, b.x);
  compute_sph_density<double>(b, b.x);
  const SphKernels<double> kern(h);
  const double expected = kern.w_poly6(0) + 6 * kern.w_poly6(a * a) + 12 * kern.w_poly6(2 * a * a);
  const std::size_t centre = (3 * 7 + 3) * 7 + 3;
  EXPECT_NEAR(b.density[centre], expected, 1e-9 * expected);
}

TEST(Sph, TwoPointsUnderPositivePressureRepel) {
  BodySpec spec = springs_only(0.0, 0.0, 2.0);
  spec.weights.beta = 1.0;
  spec.sph_h = 1.0;
  spec.sph_k = 3.0;
  spec.sph_rho0 = 0.0;  // every density is above rest: positive pressure
  SoftBody<double> b = make_spring_body<double>(spec, {{0, 0, 0}, {0.4, 0.3, 0}}, {}, "brute");
  find_sph_neighbors<double>(b, b.x);
  compute_sph_density<double>(b, b.x);
  ASSERT_GT(b.pressure[0], 0.0);
  std::vector<Vec3d> f(2, Vec3d::Zero());
  accumulate_sph_forces<double>(b, b.x, b.v, 1.0, f);
  const Vec3d away = (b.x[0] - b.x[1]).normalized();
  EXPECT_GT(f[0].dot(away), 0.999 * f[0].norm());
  EXPECT_NEAR((f[0] + f[1]).norm(), 0.0, 1e-12 * f[0].norm());
  // The seed's printed difference form gives no force at all between two equal points.
  b.change_settings([](auto& s) { s.spec.sph_form = SphPressureForm::seed_difference; });
  std::vector<Vec3d> g(2, Vec3d::Zero());
  accumulate_sph_forces<double>(b, b.x, b.v, 1.0, g);
  EXPECT_EQ(g[0], Vec3d::Zero());
}

TEST(Sph, ViscosityDampsRelativeVelocity) {
  BodySpec spec = springs_only(0.0, 0.0, 2.0);
  spec.weights.beta = 1.0;
  spec.sph_h = 1.0;
  spec.sph_k = 0.0;
  spec.sph_mu = 0.5;
  SoftBody<double> b = make_spring_body<double>(spec, {{0, 0, 0}, {0.5, 0, 0}}, {}, "brute");
  b.v[1] = {0, 1, 0};
  find_sph_neighbors<double>(b, b.x);
  compute_sph_density<double>(b, b.x);
  std::vector<Vec3d> f(2, Vec3d::Zero());
  accumulate_sph_forces<double>(b, b.x, b.v, 1.0, f);
  EXPECT_GT(f[0].y(), 0.0);  // dragged along by the faster neighbour
  EXPECT_LT(f[1].y(), 0.0);
}

TEST(Weights, AZeroWeightTermIsNotComputed) {
  BodySpec spec = springs_only(10.0, 0.1, 1.0);
  spec.weights = {1.0, 0.0, 0.0, 1.0};
  Scene s = icosphere_scene(2, 0.2, spec);
  World<double> w(s);
  w.step();
  EXPECT_EQ(w.bodies()[0].search, nullptr);  // β = 0: no neighbour search at all
  EXPECT_EQ(w.bodies()[0].neighbors.items.size(), 0u);
  EXPECT_EQ(w.frame_times()[Phase::neighbors], 0.0);
  EXPECT_EQ(w.frame_times()[Phase::sph], 0.0);
  EXPECT_EQ(w.frame_times()[Phase::pressure], 0.0);
  EXPECT_EQ(w.frame_times()[Phase::gravity], 0.0);  // added in the spring gather, no pass of its own
  EXPECT_GT(w.frame_times()[Phase::spring], 0.0);
  // ... but added: the springs' forces cancel in the sum, so the body falls at g.
  Vec3d mean_v = Vec3d::Zero();
  for (const Vec3d& v : w.bodies()[0].v) mean_v += v;
  mean_v /= static_cast<double>(w.bodies()[0].size());
  EXPECT_NEAR(mean_v.y(), s.gravity.y() * s.dt, 1e-9);
}

TEST(Weights, GravityHasAPassOfItsOwnOnlyAfterTheFluidTerm) {
  BodySpec spec = springs_only(10.0, 0.1, 1.0);
  spec.weights = {1.0, 1.0, 0.0, 1.0};  // SPH is the last term before gravity
  spec.sph_h = 0.1;
  Scene s = icosphere_scene(2, 0.2, spec);
  World<double> w(s);
  w.step();
  EXPECT_GT(w.frame_times()[Phase::gravity], 0.0);
}

TEST(Gravity, IsMassTimesG) {
  BodySpec spec = springs_only(0.0, 0.0, 4.0);
  SoftBody<double> b = make_spring_body<double>(spec, {{0, 0, 0}, {1, 0, 0}}, {}, "brute");
  std::vector<Vec3d> f(2, Vec3d::Zero());
  accumulate_gravity_forces<double>(b, Vec3d(0, -9.81, 0), 0.5, f);
  EXPECT_DOUBLE_EQ(f[1].y(), -0.5 * 2.0 * 9.81);
}

}  // namespace
}  // namespace softlab
