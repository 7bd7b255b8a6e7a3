// SPDX-License-Identifier: MIT
// Fast mass-spring (Liu, Bargteil, O'Brien & Kavan 2013, "Fast Simulation of Mass-Spring
// Systems"): implicit Euler for the springs as a local/global alternation, the rest of eq. 3.1
// (SPH, gas pressure, gravity) explicit. One step minimises
//
//   g(x) = ½ (x − y)ᵀ M (x − y) + dt² Σ_e ½ k (|x_b − x_a| − l0_e)² + ½ dt c (x − x_n)ᵀ L (x − x_n),
//   y = x_n + dt v_n + dt² M⁻¹ F_other(x_n, v_n),       k = α k_s,
//
// whose stationary point is the implicit Euler step. Liu et al. write each spring's energy as
// min over |d_e| = l0_e of ½ k |(x_b − x_a) − d_e|², and alternate:
//
//   local   d_e = l0_e (x_b − x_a) / |x_b − x_a|                       (their eq. 13)
//   global  (M + (dt² k + dt c) L) x = M y + dt² k J d + dt c L x_n          (their eq. 12)
//
// L = Σ_e (e_b − e_a)(e_b − e_a)ᵀ is the springs' graph Laplacian and (J d)_i = Σ ±d_e, + where
// i is the spring's second end. The matrix is one n × n matrix for all three coordinates and
// does not change between steps: it is factored once per topology, step and stiffness (Eigen's
// SimplicialLDLT, fill-reducing AMD order), and each iteration is a local pass and one pair of
// triangular solves that carries the three coordinates together (each factor entry is read once
// for all three). Starting guess x = y; v ← (x − x_n)/dt after `iterations` alternations.
//
// Damping: a constant matrix needs damping that does not turn with the springs, so the scheme
// damps each spring's relative velocity in full (the Laplacian term, c = α k_d; for the isotropic
// form 3.51, c = α k_d dt). For the axial form (2.4) this adds the part across the spring.
#pragma once

#include "solver/integrators/integrator.hpp"

#include <vector>

namespace softlab::inline solver {

template <class Real>
class FastMassSpring final : public Integrator<Real> {
 public:
  explicit FastMassSpring(const IntegratorSettings& s) : iterations_(s.iterations) {}
  [[nodiscard]] std::string_view name() const override { return "fast_mass_spring"; }
  void advance(SoftBody<Real>& body, Real dt, const ForceEval<Real>& eval) override;
  [[nodiscard]] int last_iterations() const override { return iterations_; }
  [[nodiscard]] bool owns_springs() const override { return true; }
  [[nodiscard]] int factorisations() const { return factorisations_; }

 private:
  using V3 = Vec3<double>;
  void factor(const SoftBody<Real>& body, double dt, double k, double c);
  void solve(std::vector<V3>& b);  // b ← A⁻¹ b, in place

  int iterations_;
  int factorisations_ = 0;
  // What the factor was built for.
  const BodyTopology* factored_ = nullptr;
  double dt_ = 0, k_ = 0, c_ = 0, mass_ = 0;
  // P A Pᵀ = L D Lᵀ: the permutation (row i of A is row perm_[i] of the factor), L's strictly
  // lower part by columns, D.
  std::vector<int> perm_, lp_, li_;
  std::vector<double> lx_, d_;
  std::vector<V3> xn_, fixed_, x_, rhs_, dir_, work_;
};

}  // namespace softlab::solver
