// SPDX-License-Identifier: MIT
// Each integrator reproduces its formula on a two-point, one-spring system, for two steps
// (the second step exercises the schemes that remember the previous Δv).
#include "solver/integrators/integrator.hpp"
#include "solver/forces/spring_force.hpp"
#include "solver/integrators/backward_euler.hpp"
#include "solver/integrators/conjugate_gradient.hpp"
#include "solver/mesh/generators.hpp"
#include "solver/scene/library.hpp"
#include "solver/world/make_body.hpp"
#include "test_util.hpp"

#include <Eigen/Dense>
#include <Eigen/IterativeLinearSolvers>

#include <random>

namespace softlab {
namespace {

constexpr double kKs = 40.0, kKd = 0.7, kM = 0.5, kDt = 0.01;

using State = std::array<Vec3d, 4>;  // x0, x1, v0, v1

// The spring force of eqs. 3.50 and 2.4 written out for two points.
std::array<Vec3d, 2> force(const State& s) {
  const Vec3d d = s[1] - s[0];
  const double l = d.norm();
  const Vec3d u = d / l;
  const Vec3d f0 = kKs * (l - 1.0) * u + kKd * (s[3] - s[2]).dot(u) * u;
  return {f0, -f0};
}

State initial() { return {Vec3d(0, 0, 0), Vec3d(1.3, 0.2, 0), Vec3d(0.1, 0, 0.2), Vec3d(-0.3, 0.5, 0)}; }

SoftBody<double> pair_body(const State& s) {
  SoftBody<double> b =
      make_spring_body<double>(springs_only(kKs, kKd, 2 * kM), {{0, 0, 0}, {1, 0, 0}}, {{0, 1}}, "brute");
  b.x = {s[0], s[1]};
  b.v = {s[2], s[3]};
  return b;
}

// Runs the library's integrator for two steps.
State run(std::string kind, int steps) {
  SoftBody<double> b = pair_body(initial());
  auto integ = make_integrator<double>(kind, {1e-14, 1000});
  const ForceEval<double> eval = [&b](std::span<const Vec3d> x, std::span<const Vec3d> v, std::span<Vec3d> f) {
    std::fill(f.begin(), f.end(), Vec3d::Zero());
    accumulate_spring_forces<double>(b, x, v, 1.0, kDt, f);
  };
  for (int n = 0; n < steps; ++n) integ->advance(b, kDt, eval);
  return {b.x[0], b.x[1], b.v[0], b.v[1]};
}

void expect_near(const State& a, const State& b, double tol) {
  for (int k = 0; k < 4; ++k)
    EXPECT_LT((a[k] - b[k]).norm(), tol) << "component " << k << ": " << a[k].transpose() << " vs " << b[k].transpose();
}

TEST(Integrators, ForwardEuler) {
  State s = initial();
  for (int n = 0; n < 2; ++n) {
    const auto f = force(s);
    s = {s[0] + kDt * s[2], s[1] + kDt * s[3], s[2] + kDt * f[0] / kM, s[3] + kDt * f[1] / kM};
  }
  expect_near(run("forward_euler", 2), s, 1e-14);
}

TEST(Integrators, SymplecticEuler) {
  State s = initial();
  for (int n = 0; n < 2; ++n) {
    const auto f = force(s);
    const Vec3d v0 = s[2] + kDt * f[0] / kM, v1 = s[3] + kDt * f[1] / kM;
    s = {s[0] + kDt * v0, s[1] + kDt * v1, v0, v1};
  }
  expect_near(run("symplectic_euler", 2), s, 1e-14);
}

TEST(Integrators, KangDesbrunEq370) {
  // Δv_i = (F_i h + k h² Σ_j Δv_j^prev) / (m + k h² n_i), n_i = 1 spring each.
  State s = initial();
  Vec3d prev0 = Vec3d::Zero(), prev1 = Vec3d::Zero();
  const double kh2 = kKs * kDt * kDt;
  for (int n = 0; n < 2; ++n) {
    const auto f = force(s);
    const Vec3d dv0 = (f[0] * kDt + kh2 * prev1) / (kM + kh2);
    const Vec3d dv1 = (f[1] * kDt + kh2 * prev0) / (kM + kh2);
    const Vec3d v0 = s[2] + dv0, v1 = s[3] + dv1;
    s = {s[0] + kDt * v0, s[1] + kDt * v1, v0, v1};
    prev0 = dv0;
    prev1 = dv1;
  }
  expect_near(run("kang_desbrun", 2), s, 1e-14);
}

TEST(Integrators, SimplifiedImplicitEq374) {
  // Δv_i = F_i h (|F_i| + k h n_i |Δv_i^prev|) / (|F_i| (m + k h² n_i)).
  State s = initial();
  Vec3d prev[2] = {Vec3d::Zero(), Vec3d::Zero()};
  for (int n = 0; n < 2; ++n) {
    const auto f = force(s);
    Vec3d dv[2];
    for (int i = 0; i < 2; ++i) {
      const double fn = f[i].norm();
      dv[i] = f[i] * kDt * (fn + kKs * kDt * prev[i].norm()) / (fn * (kM + kKs * kDt * kDt));
    }
    const Vec3d v0 = s[2] + dv[0], v1 = s[3] + dv[1];
    s = {s[0] + kDt * v0, s[1] + kDt * v1, v0, v1};
    prev[0] = dv[0];
    prev[1] = dv[1];
  }
  expect_near(run("simplified_implicit", 2), s, 1e-14);
}

TEST(Integrators, BackwardEulerSolvesTheLinearisedSystem) {
  // (M − h D − h² K) Δv = h (F + h K v), dense, with K and D of the one spring.
  State s = initial();
  for (int n = 0; n < 2; ++n) {
    const Vec3d d = s[1] - s[0];
    const double l = d.norm();
    const Vec3d u = d / l;
    const Eigen::Matrix3d uu = u * u.transpose();
    const Eigen::Matrix3d ke = kKs * (uu + std::max(0.0, 1 - 1.0 / l) * (Eigen::Matrix3d::Identity() - uu));
    const Eigen::Matrix3d de = kKd * uu;
    Eigen::Matrix<double, 6, 6> K, D;
    K << -ke, ke, ke, -ke;
    D << -de, de, de, -de;
    const Eigen::Matrix<double, 6, 6> A = kM * Eigen::Matrix<double, 6, 6>::Identity() - kDt * D - kDt * kDt * K;
    const auto f = force(s);
    Eigen::Matrix<double, 6, 1> F, V;
    F << f[0], f[1];
    V << s[2], s[3];
    const Eigen::Matrix<double, 6, 1> dv = A.ldlt().solve(kDt * (F + kDt * K * V));
    const Vec3d v0 = s[2] + dv.head<3>(), v1 = s[3] + dv.tail<3>();
    s = {s[0] + kDt * v0, s[1] + kDt * v1, v0, v1};
  }
  expect_near(run("backward_euler", 2), s, 1e-11);
}

// The dense system of one deformed, moving mesh body, spring by spring: A = M − h D − h² K and
// h (F + h K v), with the damping form's D.
std::pair<Eigen::MatrixXd, Eigen::VectorXd> dense_system(const SoftBody<double>& b, double dt) {
  const std::size_t n = b.size();
  const auto dim = Eigen::Index(3 * n);
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(dim, dim), D = Eigen::MatrixXd::Zero(dim, dim);
  for (std::size_t e = 0; e < b.topology().edges.size(); ++e) {
    const auto [i, j] = b.topology().edges[e];
    const Vec3d d = b.x[j] - b.x[i];
    const double l = d.norm();
    const Eigen::Matrix3d uu = (d / l) * (d / l).transpose();
    const Eigen::Matrix3d ke =
        b.spec().ks * (uu + std::max(0.0, 1 - b.rest_length()[e] / l) * (Eigen::Matrix3d::Identity() - uu));
    const Eigen::Matrix3d de = b.spec().damping == DampingForm::axial
                                   ? Eigen::Matrix3d(b.spec().kd * uu)
                                   : Eigen::Matrix3d(b.spec().kd * dt * Eigen::Matrix3d::Identity());
    for (const auto& [r, c, sign] : {std::tuple{i, i, -1.0}, {j, j, -1.0}, {i, j, 1.0}, {j, i, 1.0}}) {
      K.block<3, 3>(3 * r, 3 * c) += sign * ke;
      D.block<3, 3>(3 * r, 3 * c) += sign * de;
    }
  }
  const Eigen::MatrixXd A = b.point_mass() * Eigen::MatrixXd::Identity(dim, dim) - dt * D - dt * dt * K;
  const Eigen::Map<const Eigen::VectorXd> f(b.f[0].data(), dim), v(b.v[0].data(), dim);
  return {A, dt * (f + dt * K * v)};
}

SoftBody<double> moving_mesh_body(const Mesh& mesh, DampingForm damping, unsigned seed) {
  BodySpec spec = springs_only(kKs, kKd, 2.0);
  spec.damping = damping;
  SoftBody<double> b = make_soft_body<double>(spec, mesh, "brute");
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.05);
  for (auto& x : b.x) x += Vec3d(noise(rng), noise(rng), noise(rng));
  for (auto& v : b.v) v = Vec3d(noise(rng), noise(rng), noise(rng));
  for (auto& f : b.f) f = Vec3d(noise(rng), noise(rng), noise(rng));
  return b;
}

TEST(Integrators, BackwardEulerSystemMatchesTheDenseSystem) {
  // One system object over two topologies and back: the pattern is rebuilt when, and only
  // when, the springs change, and the values are right every time.
  BackwardEulerSystem<double> system;
  int builds = 0;
  for (const auto& [mesh, damping, rebuilt] : {std::tuple{icosphere(1, 0.5), DampingForm::axial, true},
                                               {icosphere(1, 0.5), DampingForm::isotropic, false},
                                               {uv_sphere(6, 5, 0.5), DampingForm::axial, true},
                                               {icosphere(1, 0.5), DampingForm::axial, true}}) {
    const SoftBody<double> b = moving_mesh_body(mesh, damping, static_cast<unsigned>(builds + 3));
    const Eigen::VectorXd rhs = system.assemble(b, kDt);
    builds += rebuilt;
    EXPECT_EQ(system.pattern_builds(), builds);
    const auto [A, expect_rhs] = dense_system(b, kDt);
    const Eigen::MatrixXd got = Eigen::MatrixXd(system.matrix());
    ASSERT_EQ(got.rows(), A.rows());
    EXPECT_LT((got - A).cwiseAbs().maxCoeff(), 1e-12 * A.cwiseAbs().maxCoeff());
    EXPECT_LT((rhs - expect_rhs).cwiseAbs().maxCoeff(), 1e-12 * expect_rhs.cwiseAbs().maxCoeff());
    // The pattern holds exactly the point and spring blocks.
    EXPECT_EQ(system.matrix().nonZeros(), Eigen::Index(9 * (b.size() + 2 * b.topology().edges.size())));
  }
}

TEST(Integrators, ConjugateGradientIsEigensWithSumsInAFixedOrder) {
  // The same algorithm as Eigen's ConjugateGradient with its diagonal preconditioner: the same
  // iteration count and, to rounding, the same answer, on backward Euler systems of two meshes
  // at a small and a large step; its answer solves the system to the tolerance asked.
  for (const auto& [mesh, dt] :
       {std::pair{icosphere(2, 0.5), 5e-4}, {icosphere(2, 0.5), 0.05}, {uv_sphere(12, 9, 0.5), 0.01}}) {
    BackwardEulerSystem<double> system;
    const SoftBody<double> b = moving_mesh_body(mesh, DampingForm::axial, 11);
    const Eigen::VectorXd rhs = system.assemble(b, dt);
    Eigen::ConjugateGradient<Eigen::SparseMatrix<double>, Eigen::Lower | Eigen::Upper> eigen;
    eigen.setTolerance(1e-9);
    eigen.setMaxIterations(500);
    eigen.compute(system.matrix());
    const Eigen::VectorXd want = eigen.solve(rhs);
    Eigen::VectorXd x;
    const CgReport got = conjugate_gradient(system.matrix(), rhs, x, 1e-9, 500);
    EXPECT_GT(got.iterations, 1) << "dt " << dt;
    EXPECT_EQ(got.iterations, eigen.iterations()) << "dt " << dt;
    // The last residual is a sum of rounding-sized terms in both: they agree to 5 % of the tolerance.
    EXPECT_NEAR(got.error, eigen.error(), 0.05 * 1e-9) << "dt " << dt;
    EXPECT_LT((x - want).norm(), 1e-9 * want.norm()) << "dt " << dt;
    EXPECT_LT((system.matrix() * x - rhs).norm(), 1e-9 * rhs.norm() * 1.0001) << "dt " << dt;
  }
  BackwardEulerSystem<double> system;
  const SoftBody<double> b = moving_mesh_body(icosphere(1, 0.5), DampingForm::axial, 5);
  const Eigen::VectorXd rhs = system.assemble(b, 0.05);
  Eigen::VectorXd x;
  EXPECT_EQ(conjugate_gradient(system.matrix(), rhs, x, 1e-12, 3).iterations, 3);  // stops at the cap
  const CgReport zero = conjugate_gradient(system.matrix(), Eigen::VectorXd::Zero(rhs.size()).eval(), x, 1e-9, 50);
  EXPECT_EQ(zero.iterations, 0);
  EXPECT_EQ(x.norm(), 0.0);
}

TEST(Integrators, PreconditionedCgGivesTheSameStepInFewerIterations) {
  // On backward Euler systems at a small and a large step: each preconditioner and the warm
  // start solve the system to the tolerance asked; block Jacobi needs fewer iterations than
  // Jacobi (within one of plain CG: an icosphere's diagonal is nearly uniform), and incomplete
  // Cholesky fewer than block Jacobi.
  for (const auto& [mesh, dt] : {std::pair{icosphere(3, 0.5), 5e-3}, {uv_sphere(24, 23, 0.5), 1.0 / 60}}) {
    BackwardEulerSystem<double> system;
    SoftBody<double> b = moving_mesh_body(mesh, DampingForm::axial, 7);
    for (auto& x : b.x) x *= 1.2;  // stretched: transverse stiffness in every block
    const Eigen::VectorXd rhs = system.assemble(b, dt);
    const double tol = 1e-8;
    const auto solve = [&](CgPreconditioner p, Eigen::VectorXd& x, bool warm = false) {
      const CgReport r = conjugate_gradient(system.matrix(), rhs, x, CgOptions{tol, 5000, p, warm});
      EXPECT_LT((system.matrix() * x - rhs).norm(), tol * rhs.norm() * 1.0001) << int(p) << " dt " << dt;
      EXPECT_LE(r.error, tol);
      return r.iterations;
    };
    Eigen::VectorXd plain, jacobi, block, ic;
    const int n_plain = solve(CgPreconditioner::none, plain);
    const int n_jacobi = solve(CgPreconditioner::jacobi, jacobi);
    const int n_block = solve(CgPreconditioner::block_jacobi, block);
    const int n_ic = solve(CgPreconditioner::incomplete_cholesky, ic);
    EXPECT_LE(n_jacobi, n_plain + 1) << "dt " << dt;  // nearly uniform diagonal: rounding decides one
    EXPECT_LT(n_block, n_jacobi) << "dt " << dt;
    EXPECT_LT(n_ic, n_block) << "dt " << dt;
    // The same step within the tolerance: ‖x − x_plain‖ ≤ ‖A⁻¹‖ ‖r‖, bounded by the mass.
    const double bound = 2 * tol * rhs.norm() / b.point_mass();
    for (const Eigen::VectorXd* x : {&jacobi, &block, &ic}) EXPECT_LT((*x - plain).norm(), bound) << "dt " << dt;
    // Warm: from the answer, no iteration; from a nearby guess (the last step's), fewer.
    Eigen::VectorXd from_answer = plain;
    EXPECT_EQ(solve(CgPreconditioner::block_jacobi, from_answer, true), 0);
    Eigen::VectorXd nearby = 0.9 * plain;
    EXPECT_LT(solve(CgPreconditioner::block_jacobi, nearby, true), n_block) << "dt " << dt;
    Eigen::VectorXd wrong_size = Eigen::VectorXd::Ones(3);  // not a guess for this system: from 0
    EXPECT_EQ(solve(CgPreconditioner::block_jacobi, wrong_size, true), n_block);
  }
}

TEST(Integrators, Rk4) {
  const auto deriv = [](const State& s) -> State {
    const auto f = force(s);
    return {s[2], s[3], f[0] / kM, f[1] / kM};
  };
  const auto add = [](const State& s, double c, const State& k) {
    State r;
    for (int i = 0; i < 4; ++i) r[i] = s[i] + c * k[i];
    return r;
  };
  State s = initial();
  for (int n = 0; n < 2; ++n) {
    const State k1 = deriv(s), k2 = deriv(add(s, kDt / 2, k1)), k3 = deriv(add(s, kDt / 2, k2)),
                k4 = deriv(add(s, kDt, k3));
    for (int i = 0; i < 4; ++i) s[i] += kDt / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
  }
  expect_near(run("rk4", 2), s, 1e-13);
}

// A scheme with one point pass completes the force with the caller's finishing block right
// before each point's update: the same step, to the bit, as the whole force from eval. The
// others cannot run such a block at the right time, and say so.
TEST(Integrators, AFinishingBlockCompletesTheForceBeforeTheUpdate) {
  const Vec3d extra(0.3, -2.0, 0.7);
  for (const IntegratorInfo& info : integrators()) {
    SCOPED_TRACE(info.name);
    SoftBody<double> whole = pair_body(initial()), split = pair_body(initial());
    auto a = make_integrator<double>(info.name, {1e-14, 1000});
    auto b = make_integrator<double>(info.name, {1e-14, 1000});
    const auto springs = [](SoftBody<double>& body, std::span<const Vec3d> x, std::span<const Vec3d> v,
                            std::span<Vec3d> f) {
      std::fill(f.begin(), f.end(), Vec3d::Zero());
      accumulate_spring_forces<double>(body, x, v, 1.0, kDt, f);
    };
    const ForceEval<double> full = [&](auto x, auto v, auto f) {
      springs(whole, x, v, f);
      for (Vec3d& fi : f) fi += extra;
    };
    const ForceEval<double> part = [&](auto x, auto v, auto f) { springs(split, x, v, f); };
    int finished = 0;
    const PointBlock finish = [&](std::size_t begin, std::size_t end) {
      for (std::size_t i = begin; i < end; ++i) split.f[i] += extra;
      finished += static_cast<int>(end - begin);
    };
    if (!a->fuses_point_pass()) {
      EXPECT_THROW(b->advance_then(split, kDt, part, {}, finish), InternalError);
      continue;
    }
    for (int n = 0; n < 2; ++n) {
      a->advance(whole, kDt, full);
      b->advance_then(split, kDt, part, {}, finish);
    }
    EXPECT_EQ(finished, 4);  // each point once per step
    EXPECT_EQ(split.x, whole.x);
    EXPECT_EQ(split.v, whole.v);
    EXPECT_NE(whole.x, pair_body(initial()).x);
  }
}

// Each integrator's own checks (free fall, a spring's period, momentum, 1 and 2 threads) are the
// harness's (harness/integrator_suite.cpp); here, the table's lookup.
TEST(Integrators, NamesFindTheirEntryAndUnknownOnesAreRefused) {
  for (const IntegratorInfo& i : integrators()) EXPECT_EQ(&find_integrator(i.name), &i);
  test::expect_input_error([] { (void)find_integrator("leapfrog"); }, {"unknown integrator 'leapfrog'", "rk4"});
}

}  // namespace
}  // namespace softlab
