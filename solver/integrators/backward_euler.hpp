// SPDX-License-Identifier: MIT
// Linearised backward Euler (Baraff & Witkin 1998), the implicit reference:
//   (M − dt ∂F/∂v − dt² ∂F/∂x) Δv = dt (F(t) + dt ∂F/∂x v(t)),   v ← v + Δv, p ← p + dt v,
// solved by conjugate gradient (solver/integrators/conjugate_gradient.hpp): by default block-Jacobi
// preconditioned and started from the last step's Δv (simulation.cg_preconditioner,
// simulation.cg_warm_start); the `solver_iterations` column reports its iterations per step.
// The Jacobians are those of the weighted spring and damping forces (α·3.49–3.51); SPH,
// pressure and gravity enter explicitly through F(t). Each spring's stiffness block is
//   K_e = α k_s [d̂d̂ᵀ + max(0, 1 − l0/l)(I − d̂d̂ᵀ)],
// with the transverse term clamped at zero for compressed springs so the system stays
// symmetric positive definite and CG applies.
//
// The matrix's sparsity is the mesh's: a 3×3 block per point and two per spring. It is built
// once per topology (BackwardEulerSystem); each step rewrites only the values, and ∂F/∂x v is
// summed spring by spring without a matrix.
#pragma once

#include "solver/integrators/integrator.hpp"
#include "solver/mesh/mesh.hpp"

#include <Eigen/SparseCore>

#include <array>
#include <vector>

namespace softlab::inline solver {

template <class Real>
class BackwardEulerSystem {
 public:
  using Vector = Eigen::Matrix<Real, Eigen::Dynamic, 1>;

  // Fills A = M − dt D − dt² K for the body's current positions (rebuilding the pattern only
  // when the body's springs differ from the last call's) and returns dt (F + dt K v).
  Vector assemble(const SoftBody<Real>& body, Real dt);

  [[nodiscard]] const Eigen::SparseMatrix<Real>& matrix() const { return a_; }
  [[nodiscard]] int pattern_builds() const { return pattern_builds_; }

 private:
  void build_pattern(std::size_t points, const std::vector<Edge>& edges);

  std::vector<Edge> edges_;  // the springs the pattern was built for
  std::size_t points_ = 0;
  Eigen::SparseMatrix<Real> a_;  // compressed, column-major
  // Value offsets of block (r, c)'s three columns: entry (3r + i, 3c + j) is at offset[j] + i.
  using BlockAt = std::array<Eigen::Index, 3>;
  std::vector<BlockAt> diagonal_;            // per point
  std::vector<std::array<BlockAt, 2>> off_;  // per spring: blocks (a, b) and (b, a)
  int pattern_builds_ = 0;
};

template <class Real>
class BackwardEuler final : public Integrator<Real> {
 public:
  explicit BackwardEuler(const IntegratorSettings& s) : settings_(s) {}
  [[nodiscard]] std::string_view name() const override { return "backward_euler"; }
  void advance(SoftBody<Real>& body, Real dt, const ForceEval<Real>& eval) override;

  [[nodiscard]] int last_iterations() const override { return iterations_; }
  [[nodiscard]] double last_error() const { return error_; }

 private:
  IntegratorSettings settings_;
  BackwardEulerSystem<Real> system_;
  typename BackwardEulerSystem<Real>::Vector dv_;
  int iterations_ = 0;
  double error_ = 0;
};

}  // namespace softlab::solver
