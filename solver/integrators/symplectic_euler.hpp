// SPDX-License-Identifier: MIT
// Symplectic (semi-implicit) Euler, the seed's "explicit" scheme (Fig. 4-20):
//   v(t+dt) = v(t) + dt F(t)/m,   p(t+dt) = p(t) + dt v(t+dt).
#pragma once

#include "solver/integrators/integrator.hpp"

namespace softlab::inline solver {

template <class Real>
class SymplecticEuler final : public FusedPointPass<Real> {
 public:
  [[nodiscard]] std::string_view name() const override { return "symplectic_euler"; }
  void advance_then(SoftBody<Real>& body, Real dt, const ForceEval<Real>& eval, const PointBlock& then,
                    const PointBlock& finish) override;
};

}  // namespace softlab::solver
