// Linearised backward Euler (Baraff & Witkin 1998), the implicit reference:
//   (M − h ∂F/∂v − h² ∂F/∂x) Δv = h (F(t) + h ∂F/∂x v(t)),   v ← v + Δv, p ← p + h v,
// solved with Eigen's sparse conjugate gradient (diagonal preconditioner). The Jacobians are
// those of the weighted spring and damping forces (α·3.49–3.51); SPH, pressure and gravity enter
// explicitly through F(t). Each spring's stiffness block is
//   K_e = α k_s [d̂d̂ᵀ + max(0, 1 − l0/l)(I − d̂d̂ᵀ)],
// with the transverse term clamped at zero for compressed springs so the system stays
// symmetric positive definite and CG applies.
#pragma once

#include "solver/integrator.hpp"

namespace softlab {

template <class Real>
class BackwardEuler final : public Integrator<Real> {
 public:
  explicit BackwardEuler(const IntegratorSettings& s) : settings_(s) {}
  [[nodiscard]] std::string_view name() const override { return "backward_euler"; }
  void advance(SoftBody<Real>& body, Real dt, const ForceEval<Real>& eval) override;

  [[nodiscard]] int last_iterations() const { return iterations_; }
  [[nodiscard]] double last_error() const { return error_; }

 private:
  IntegratorSettings settings_;
  int iterations_ = 0;
  double error_ = 0;
};

}  // namespace softlab
