// SPDX-License-Identifier: MIT
// The seed's simplified implicit scheme, eq. 3.74:
//   Δv_i = F_i dt (|F_i| + k dt n_i |Δv_i^prev|) / (|F_i| (m_i + k dt² n_i)),   Δv_i = 0 if F_i = 0,
// with k = α·k_s, n_i the springs at i and Δv_i^prev this point's previous Δv.
// Then v ← v + Δv, p ← p + dt v.
#pragma once

#include "solver/integrators/integrator.hpp"

namespace softlab::inline solver {

template <class Real>
class SimplifiedImplicit final : public Integrator<Real> {
 public:
  [[nodiscard]] std::string_view name() const override { return "simplified_implicit"; }
  void advance(SoftBody<Real>& body, Real dt, const ForceEval<Real>& eval) override;
};

}  // namespace softlab::solver
