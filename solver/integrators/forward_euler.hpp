// SPDX-License-Identifier: MIT
// Explicit (forward) Euler: p ← p + dt v(t), then v ← v + dt F(t)/m.
#pragma once

#include "solver/integrators/integrator.hpp"

namespace softlab::inline solver {

template <class Real>
class ForwardEuler final : public FusedPointPass<Real> {
 public:
  [[nodiscard]] std::string_view name() const override { return "forward_euler"; }
  void advance_then(SoftBody<Real>& body, Real dt, const ForceEval<Real>& eval, const PointBlock& then,
                    const PointBlock& finish) override;
};

}  // namespace softlab::solver
