// Explicit (forward) Euler: p ← p + h v(t), then v ← v + h F(t)/m.
#pragma once

#include "solver/integrator.hpp"

namespace softlab {

template <class Real>
class ForwardEuler final : public Integrator<Real> {
 public:
  [[nodiscard]] std::string_view name() const override { return "forward_euler"; }
  void advance(SoftBody<Real>& body, Real dt, const ForceEval<Real>& eval) override;
};

}  // namespace softlab
