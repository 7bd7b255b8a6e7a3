// SPDX-License-Identifier: MIT
// Extended position-based dynamics (Macklin, Müller & Chentanez 2016, "XPBD: Position-Based
// Simulation of Compliant Constrained Dynamics"; the seed's section 3.3.5 cites position-based
// dynamics). Each spring is a distance constraint C_e = |p_b − p_a| − l0 with compliance
// α̃ = 1/(α k_s dt²); the rest of eq. 3.1 (SPH, gas pressure, gravity) enters as a force:
//
//   v ← v + dt F/m,   p ← x + dt v                               predict
//   λ ← 0; `iterations` times, colour by colour:
//     Δλ_e = (−C_e − α̃ λ_e − γ ∇C_e·(p − x)) / ((1 + γ)(w_a + w_b) + α̃)     (XPBD eqs. 18, 26)
//     λ_e += Δλ_e,   p_a −= w_a Δλ_e n̂,   p_b += w_b Δλ_e n̂       (n̂ = (p_b − p_a)/|p_b − p_a|)
//   v ← (p − x)/dt,   x ← p
//
// with w = 1/m and the damping along the spring γ = α̃ dt² c / dt, where c = α k_d (the axial
// form, eq. 2.4, exactly: its force is −c (∇C·v) ∇C) or α k_d dt (the isotropic form 3.51; its
// part across the spring is left out). As the iterations grow, a step approaches the implicit
// Euler step of the springs (the other forces explicit) but does not reach it where springs
// turn: each projection moves points along the gradient at its own iterate (XPBD drops that
// term of Newton's step). Where the directions settle, as in a hanging chain's static
// equilibrium, it converges (tests/solver/large_step_test.cpp).
//
// Gauss–Seidel over a colouring of the springs: no two springs of a colour share a point, so a
// colour's springs are projected in parallel with disjoint writes, and every thread count gives
// the same bits. The colouring is greedy and computed once per topology; the springs are kept in
// colour order beside their rest length, λ and span x_b − x_a at the step's start, so that an
// iteration reads those in sequence and only the moving ends p at random.
#pragma once

#include "solver/integrators/integrator.hpp"

#include <vector>

namespace softlab::inline solver {

// Springs by colour: each list holds edge indices in increasing order, and no two springs of
// one list share an end. Greedy: each spring takes the lowest colour neither end has yet.
[[nodiscard]] std::vector<std::vector<Index>> colour_springs(std::size_t points, const std::vector<Edge>& edges);

template <class Real>
class Xpbd final : public Integrator<Real> {
 public:
  explicit Xpbd(const IntegratorSettings& s) : iterations_(s.iterations) {}
  [[nodiscard]] std::string_view name() const override { return "xpbd"; }
  void advance(SoftBody<Real>& body, Real dt, const ForceEval<Real>& eval) override;
  [[nodiscard]] int last_iterations() const override { return iterations_; }
  [[nodiscard]] bool owns_springs() const override { return true; }

 private:
  struct Spring {
    Index a, b, edge;  // its ends and its index in the topology's edge list
  };
  int iterations_;
  const BodyTopology* coloured_ = nullptr;  // the topology order_ belongs to
  std::vector<Spring> order_;               // the springs colour by colour
  std::vector<std::size_t> colour_begin_;   // colour c is order_[colour_begin_[c], colour_begin_[c + 1])
  std::vector<Vec3<Real>> span_;            // per spring of order_: x_b − x_a at the step's start
  std::vector<Real> rest_, lambda_;         // per spring of order_
  std::vector<Vec3<Real>> p_;
};

}  // namespace softlab::solver
