// SPDX-License-Identifier: MIT
// The large-step schemes against closed forms and against the implicit Euler step they
// approach: XPBD (solver/integrators/xpbd.hpp) and fast mass-spring (solver/integrators/fast_mass_spring.hpp).
#include "implicit_reference.hpp"
#include "solver/integrators/fast_mass_spring.hpp"
#include "solver/integrators/xpbd.hpp"
#include "solver/mesh/generators.hpp"
#include "solver/scene/library.hpp"
#include "solver/world/make_body.hpp"
#include "test_util.hpp"

#include <random>
#include <set>

namespace softlab {
namespace {

// A body of points and springs, and the step's other force: gravity on every point.
struct Case {
  SoftBody<double> body;
  Vec3d gravity;
};

Case chain_case(double ks, double kd, DampingForm damping, unsigned seed) {
  // Five points in a bent, stretched chain with a cross spring, moving.
  const std::vector<Vec3d> points{{0, 0, 0}, {1, 0, 0}, {2, 0.2, 0}, {3, 0.1, 0.3}, {4, -0.2, 0.1}};
  BodySpec spec = springs_only(ks, kd, 5 * 0.2);
  spec.damping = damping;
  Case c{make_spring_body<double>(spec, points, {{0, 1}, {1, 2}, {2, 3}, {3, 4}, {1, 3}}, "brute"), {0, -9.81, 0}};
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.15);
  for (auto& x : c.body.x) x = 1.15 * x + Vec3d(noise(rng), noise(rng), noise(rng));
  for (auto& v : c.body.v) v = Vec3d(noise(rng), noise(rng), noise(rng));
  return c;
}

ForceEval<double> gravity_only(const Case& c) {
  return [&c](std::span<const Vec3d>, std::span<const Vec3d>, std::span<Vec3d> f) {
    for (auto& fi : f) fi = c.body.point_mass() * c.gravity;
  };
}

test::SpringSystem system_of(const Case& c, double h, double damping) {
  test::SpringSystem s;
  s.x = c.body.x;
  s.v = c.body.v;
  s.force.assign(c.body.size(), c.body.point_mass() * c.gravity);
  s.springs = c.body.topology().edges;
  s.rest = c.body.rest_length();
  s.k = c.body.spec().ks;
  s.c = damping;
  s.mass = c.body.point_mass();
  s.h = h;
  return s;
}

IntegratorSettings with_iterations(int n) {
  IntegratorSettings s;
  s.iterations = n;
  return s;
}

TEST(Xpbd, OneConstraintIsProjectedInClosedForm) {
  // Two points, one spring, one iteration: the projection of XPBD's eqs. 18 and 26, by hand.
  const double ks = 300, kd = 2.0, m = 0.25, h = 0.02;
  for (const DampingForm form : {DampingForm::axial, DampingForm::isotropic}) {
    BodySpec spec = springs_only(ks, kd, 2 * m);
    spec.damping = form;
    SoftBody<double> b = make_spring_body<double>(spec, {{0, 0, 0}, {1, 0, 0}}, {{0, 1}}, "brute");
    b.x = {Vec3d(0, 0, 0), Vec3d(1.6, 0.3, -0.2)};
    b.v = {Vec3d(0.5, -1, 0.2), Vec3d(-0.4, 0.3, 1)};
    const Vec3d g(0, -9.81, 0);
    const std::array<Vec3d, 2> x0{b.x[0], b.x[1]};
    std::array<Vec3d, 2> p;
    for (int i = 0; i < 2; ++i) p[i] = x0[i] + h * (b.v[i] + h * g);
    const double w = 1 / m, compliance = 1 / (ks * h * h);
    const double c = form == DampingForm::axial ? kd : kd * h;
    const double gamma = compliance * c * h;
    const Vec3d d = p[1] - p[0];
    const Vec3d u = d.normalized();
    const double moved = u.dot((p[1] - x0[1]) - (p[0] - x0[0]));
    const double dl = (-(d.norm() - 1.0) - gamma * moved) / ((1 + gamma) * 2 * w + compliance);
    const Vec3d want0 = p[0] - w * dl * u, want1 = p[1] + w * dl * u;

    Xpbd<double> xpbd(with_iterations(1));
    xpbd.advance(b, h, [&](std::span<const Vec3d>, std::span<const Vec3d>, std::span<Vec3d> f) {
      for (auto& fi : f) fi = m * g;
    });
    EXPECT_LT((b.x[0] - want0).norm(), 1e-14);
    EXPECT_LT((b.x[1] - want1).norm(), 1e-14);
    EXPECT_LT((b.v[0] - (want0 - x0[0]) / h).norm(), 1e-12);
    EXPECT_LT((b.v[1] - (want1 - x0[1]) / h).norm(), 1e-12);
    // The constraint's two ends move by equal and opposite amounts: momentum is kept.
    EXPECT_LT((b.x[0] + b.x[1] - p[0] - p[1]).norm(), 1e-14);
  }
}

TEST(Xpbd, ConvergesToTheStaticEquilibriumOfAHangingChainAsIterationsGrow) {
  // A vertical chain of N points held at its top by a force equal to its weight. Its static
  // equilibrium is closed-form: spring j from the top carries the weight of the N − 1 − j points
  // below it, so it stretches by (N − 1 − j) m g / k, and the centre of mass stays put (no net
  // force). One step of h = 1000 s from the unstretched chain is that equilibrium to
  // O(m / (k h²)): the inertia term of the implicit step vanishes. XPBD approaches it as the
  // iterations grow (Gauss–Seidel along a chain needs about N² of them).
  constexpr int kN = 8;
  const double ks = 50, m = 0.1, g = 9.81, h = 1000;
  std::vector<Vec3d> points;
  std::vector<Edge> springs;
  for (int i = 0; i < kN; ++i) points.emplace_back(0.1 * i, -0.5 * i, 0.2);  // slanted: not along an axis
  for (int i = 0; i + 1 < kN; ++i) springs.push_back({Index(i), Index(i + 1)});
  const Vec3d down = Vec3d(0.1, -0.5, 0).normalized();
  std::vector<Vec3d> want(kN);
  Vec3d com_rest = Vec3d::Zero(), com_want = Vec3d::Zero();
  want[0] = points[0];
  for (int i = 1; i < kN; ++i)
    want[std::size_t(i)] = want[std::size_t(i) - 1] + (points[1] - points[0]) + (kN - i) * m * g / ks * down;
  for (int i = 0; i < kN; ++i) com_rest += points[std::size_t(i)] / kN, com_want += want[std::size_t(i)] / kN;
  for (auto& w : want) w += com_rest - com_want;
  double last = 1e300;
  for (const int iterations : {1, 4, 16, 64, 256}) {
    SoftBody<double> b = make_spring_body<double>(springs_only(ks, 0, kN * m), points, springs, "brute");
    Xpbd<double> xpbd(with_iterations(iterations));
    xpbd.advance(b, h, [&](std::span<const Vec3d>, std::span<const Vec3d>, std::span<Vec3d> f) {
      for (auto& fi : f) fi = m * g * down;  // gravity along the chain
      f[0] -= kN * m * g * down;             // the hand at the top
    });
    const double error = test::max_distance(b.x, want);
    EXPECT_LT(error, last) << iterations << " iterations";
    last = error;
  }
  EXPECT_LT(last, 1e-6 * (kN - 1) * m * g / ks);  // against the top spring's stretch
}

TEST(Xpbd, OneStepStaysNearTheImplicitEulerStep) {
  // Where the springs turn during the step, XPBD's fixed point is not implicit Euler's: each
  // projection moves points along the gradient of its own iterate, and the sum of those is not
  // ∇C(x) λ at the end. The gap stays a small part of the step's motion.
  for (const double h : {1e-3, 1.0 / 60}) {
    Case c = chain_case(500, 0, DampingForm::axial, 3);
    const auto start = c.body.x;
    const auto want = test::implicit_euler_positions(system_of(c, h, 0));
    Xpbd<double> xpbd(with_iterations(200));
    xpbd.advance(c.body, h, gravity_only(c));
    EXPECT_LT(test::max_distance(c.body.x, want), 0.1 * test::max_distance(want, start)) << "h " << h;
  }
}

TEST(Xpbd, SpringsOfOneColourShareNoPoint) {
  for (const Mesh& mesh : {icosphere(3, 1.0), uv_sphere(32, 63, 0.5), floor_grid(20, 1.0)}) {
    const MeshTopology t = build_topology(mesh);
    const auto colours = colour_springs(mesh.points.size(), t.edges);
    std::size_t springs = 0;
    for (const auto& colour : colours) {
      std::set<Index> ends;
      for (const Index e : colour) {
        EXPECT_TRUE(ends.insert(t.edges[e][0]).second);
        EXPECT_TRUE(ends.insert(t.edges[e][1]).second);
      }
      springs += colour.size();
    }
    EXPECT_EQ(springs, t.edges.size());  // every spring has exactly one colour
    std::size_t degree = 0;
    for (std::size_t i = 0; i < mesh.points.size(); ++i) degree = std::max(degree, t.point_edges.row_size(i));
    EXPECT_LE(colours.size(), 2 * degree - 1);  // greedy's bound
  }
}

TEST(FastMassSpring, FirstIterationIsTheLocalGlobalStepByHand) {
  // Three points, two springs: d_e from the initial guess y, then the 3×3 global solve.
  const double ks = 200, kd = 0.5, m = 0.3, h = 0.02;
  for (const DampingForm form : {DampingForm::axial, DampingForm::isotropic}) {
    BodySpec spec = springs_only(ks, kd, 3 * m);
    spec.damping = form;
    SoftBody<double> b =
        make_spring_body<double>(spec, {{0, 0, 0}, {1, 0, 0}, {1.8, 0.6, 0}}, {{0, 1}, {1, 2}}, "brute");
    b.x = {Vec3d(0, 0, 0), Vec3d(1.3, 0.1, 0), Vec3d(1.9, 0.9, 0.2)};
    b.v = {Vec3d(0, 1, 0), Vec3d(0.5, 0, -0.5), Vec3d(-1, 0, 0.3)};
    const Vec3d g(0, -9.81, 0);
    const double c = form == DampingForm::axial ? kd : kd * h;
    Eigen::Matrix3d laplacian;
    laplacian << 1, -1, 0, -1, 2, -1, 0, -1, 1;
    Eigen::Matrix<double, 3, 3> xn, y;  // rows: points
    for (int i = 0; i < 3; ++i) {
      xn.row(i) = b.x[std::size_t(i)].transpose();
      y.row(i) = (b.x[std::size_t(i)] + h * b.v[std::size_t(i)] + h * h * g).transpose();
    }
    Eigen::Matrix<double, 2, 3> d;
    for (int e = 0; e < 2; ++e) {
      const Eigen::RowVector3d diff = y.row(e + 1) - y.row(e);
      d.row(e) = b.rest_length()[std::size_t(e)] * diff / diff.norm();
    }
    Eigen::Matrix<double, 3, 3> jd;  // J d: −d_e at the first end, +d_e at the second
    jd.row(0) = -d.row(0);
    jd.row(1) = d.row(0) - d.row(1);
    jd.row(2) = d.row(1);
    const Eigen::Matrix3d a = m * Eigen::Matrix3d::Identity() + (h * h * ks + h * c) * laplacian;
    const Eigen::Matrix<double, 3, 3> want = a.lu().solve(m * y + h * h * ks * jd + h * c * laplacian * xn);

    FastMassSpring<double> fms(with_iterations(1));
    fms.advance(b, h, [&](std::span<const Vec3d>, std::span<const Vec3d>, std::span<Vec3d> f) {
      for (auto& fi : f) fi = b.point_mass() * g;
    });
    for (int i = 0; i < 3; ++i) {
      EXPECT_LT((b.x[std::size_t(i)] - want.row(i).transpose()).norm(), 1e-12) << i;
      EXPECT_LT((b.v[std::size_t(i)] - (want.row(i) - xn.row(i)).transpose() / h).norm(), 1e-10) << i;
    }
  }
}

TEST(FastMassSpring, ItsFixedPointIsTheNewtonSolvedImplicitEulerStep) {
  for (const double h : {1e-3, 1.0 / 60}) {
    for (const double kd : {0.0, 0.8}) {
      Case c = chain_case(500, kd, DampingForm::axial, 5);
      const auto want = test::implicit_euler_positions(system_of(c, h, kd));
      FastMassSpring<double> fms(with_iterations(400));
      fms.advance(c.body, h, gravity_only(c));
      EXPECT_LT(test::max_distance(c.body.x, want), 1e-8) << "h " << h << ", kd " << kd;
    }
  }
}

TEST(FastMassSpring, FactorsOncePerTopologyAndStep) {
  Case c = chain_case(500, 0.1, DampingForm::axial, 9);
  FastMassSpring<double> fms(with_iterations(3));
  for (int n = 0; n < 4; ++n) fms.advance(c.body, 0.01, gravity_only(c));
  EXPECT_EQ(fms.factorisations(), 1);
  fms.advance(c.body, 0.005, gravity_only(c));  // a new step: a new factor
  EXPECT_EQ(fms.factorisations(), 2);
  c.body.change_settings([](auto& s) { s.spec.ks *= 2; });  // a new stiffness (a study changing ks): a new factor
  fms.advance(c.body, 0.005, gravity_only(c));
  EXPECT_EQ(fms.factorisations(), 3);
}

}  // namespace
}  // namespace softlab
