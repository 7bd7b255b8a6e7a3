// SPDX-License-Identifier: MIT
// The fluid strength S (solver/forces/fluid_strength.hpp): the closed form against a finite-difference
// probe of the real force kernels on three meshes, a scene's strength setting k, and the SPH
// search's answer to a blown-up point.
#include "solver/forces/fluid_strength.hpp"
#include "core/errors.hpp"
#include "solver/forces/sph_force.hpp"
#include "solver/forces/spring_force.hpp"
#include "solver/scene/builtin_scenes.hpp"
#include "solver/world/make_body.hpp"
#include "test_util.hpp"

namespace softlab {
namespace {

enum class Term { springs, fluid };

// W = −Σ_i F_i · δx_i for the compression δx_i = −ε (x0_i − c), from the kernels the solver runs
// (springs: eq. 3.50; fluid: the neighbour search, 3.52–3.54 in the symmetric form), unweighted.
double restoring_work(SoftBody<double>& b, Term term, double eps) {
  Vec3<double> c = Vec3<double>::Zero();
  for (const auto& p : b.x0()) c += p;
  c /= double(b.size());
  std::vector<Vec3<double>> x(b.size()), dx(b.size()), v(b.size(), Vec3<double>::Zero()),
      f(b.size(), Vec3<double>::Zero());
  for (std::size_t i = 0; i < b.size(); ++i) {
    dx[i] = -eps * (b.x0()[i] - c);
    x[i] = b.x0()[i] + dx[i];
  }
  if (term == Term::springs) {
    accumulate_spring_forces<double>(b, x, v, 1.0, 1e-3, f);
  } else {
    find_sph_neighbors<double>(b, x);
    compute_sph_density<double>(b, x);
    accumulate_sph_forces<double>(b, x, v, 1.0, f);
  }
  double w = 0;
  for (std::size_t i = 0; i < b.size(); ++i) w -= f[i].dot(dx[i]);
  return w;
}

// The probe: both works at ±ε averaged (the ε³ terms cancel), their ratio.
double probed_strength(SoftBody<double>& b) {
  const double eps = 1e-4;
  const auto work = [&](Term t) { return 0.5 * (restoring_work(b, t, eps) + restoring_work(b, t, -eps)); };
  return work(Term::fluid) / work(Term::springs);
}

BodySpec sphere_spec(std::string generator, double h) {
  BodySpec s;
  s.name = generator;
  s.mesh.generator = generator;
  s.mesh.subdivisions = 2;
  s.mesh.segments = 16;
  s.mesh.rings = 15;
  s.mesh.radius = 0.5;
  s.mass = 1.0;
  s.ks = 80.0;
  s.sph_h = h;
  s.sph_k = 3.0;
  s.weights = {1.0, 1.0, 0.0, 0.0};
  return s;
}

std::vector<BodySpec> three_bodies() {
  BodySpec face = load_scene("face").bodies[0];  // an open mesh read from a file
  face.weights.beta = 1.0;
  face.sph_k = 0.5;
  face.sph_strength.reset();
  return {sphere_spec("icosphere", 0.3), sphere_spec("uv_sphere", 0.2), face};
}

TEST(FluidStrength, TheClosedFormEqualsAFiniteDifferenceProbeOfTheKernels) {
  for (const BodySpec& spec : three_bodies()) {
    SoftBody<double> b = make_soft_body<double>(spec, "grid");
    ASSERT_GT(b.fluid_strength(), 0) << spec.name;
    EXPECT_EQ(b.fluid_strength(), spec.sph_k * fluid_strength_per_k(b)) << "linear in k";
    const double probe = probed_strength(b);  // leaves the compressed shape's neighbour lists
    EXPECT_NEAR(b.fluid_strength() / probe, 1.0, 1e-6)
        << spec.name << ": S " << b.fluid_strength() << ", probe " << probe;
  }
}

TEST(FluidStrength, AStrengthInTheSceneSetsTheGasConstant) {
  for (double wanted : {0.05, 1.0, 4.0}) {
    BodySpec spec = sphere_spec("uv_sphere", 0.2);
    spec.sph_strength = wanted;
    SoftBody<double> b = make_soft_body<double>(spec, "grid");
    EXPECT_EQ(b.fluid_strength(), wanted);
    EXPECT_NEAR(b.spec().sph_k * fluid_strength_per_k(b), wanted, 1e-12 * wanted);
    EXPECT_NEAR(probed_strength(b) / wanted, 1.0, 1e-6);
  }
}

TEST(FluidStrength, NoSpringsToCompareWithIsAClearError) {
  BodySpec spec = sphere_spec("icosphere", 0.3);
  spec.ks = 0;
  EXPECT_TRUE(std::isinf(make_soft_body<double>(spec, "grid").fluid_strength())) << "k given: reported, not refused";
  spec.sph_strength = 1.0;
  test::expect_input_error([&] { (void)make_soft_body<double>(spec, "grid"); },
                           {"body 'icosphere'", "body.sph.strength", "ks > 0"});
}

TEST(FluidStrength, ABodyWithoutFluidHasNone) {
  BodySpec spec = sphere_spec("icosphere", 0.3);
  spec.weights.beta = 0;
  EXPECT_TRUE(std::isnan(make_soft_body<double>(spec, "grid").fluid_strength()));
}

// The gas constant given as a fluid strength (solver/forces/fluid_strength.hpp): one of the two, and an
// override of either replaces the other.
TEST(SceneValidation, KAndStrengthAreTwoWaysToSayOneThing) {
  const std::string body = "[[body]]\nmesh = { generator = \"icosphere\" }\n[body.sph]\n";
  test::expect_input_error([&] { (void)parse_scene(body + "k = 2\nstrength = 1\n", "s.toml", "."); },
                           {"s.toml:5:", "sph.strength", "give k or strength, not both"});
  const Scene by_strength = parse_scene(body + "strength = 0.5\n", "s.toml", ".");
  EXPECT_EQ(by_strength.bodies[0].sph_strength, 0.5);
  const Scene swept_k = parse_scene(body + "strength = 0.5\n", "s.toml", ".", std::vector<Override>{{"k", "3"}});
  EXPECT_FALSE(swept_k.bodies[0].sph_strength.has_value());
  EXPECT_EQ(swept_k.bodies[0].sph_k, 3.0);
  const Scene swept_s = parse_scene(body + "k = 2\n", "s.toml", ".", std::vector<Override>{{"strength", "0.25"}});
  EXPECT_EQ(swept_s.bodies[0].sph_strength, 0.25);
  test::expect_input_error([&] { (void)parse_scene(body + "strength = -1\n", "s.toml", "."); },
                           {"s.toml:4:", "sph.strength", ">= 0"});
}

// A point gone non-finite inside a step (an RK4 stage) is a blow-up the run reports, not bad input.
TEST(FluidStrength, ANonFinitePointInTheSearchIsASimulationError) {
  SoftBody<double> b = make_soft_body<double>(sphere_spec("icosphere", 0.3), "grid");
  std::vector<Vec3<double>> x = b.x;
  x[1].y() = std::numeric_limits<double>::quiet_NaN();
  try {
    find_sph_neighbors<double>(b, x);
    ADD_FAILURE() << "no error";
  } catch (const SimulationError& e) {
    EXPECT_NE(std::string(e.what()).find("point 1"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("body 'icosphere'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace softlab
