// SPDX-License-Identifier: MIT
// Kang/Desbrun approximate implicit Euler, eq. 3.70:
//   Δv_i = (F_i dt + k dt² Σ_{j∈N(i)} Δv_j) / (m_i + k dt² n_i),
// where N(i) are the points sharing a spring with i, n_i their number, k = α·k_s, and the
// neighbours' Δv_j are those of the previous step. Then v ← v + Δv, p ← p + dt v.
#pragma once

#include "solver/integrators/integrator.hpp"

namespace softlab::inline solver {

template <class Real>
class KangDesbrun final : public Integrator<Real> {
 public:
  [[nodiscard]] std::string_view name() const override { return "kang_desbrun"; }
  void advance(SoftBody<Real>& body, Real dt, const ForceEval<Real>& eval) override;

 private:
  std::vector<Vec3<Real>> dv_;  // this step's Δv (body.dv_prev keeps the previous step's)
};

}  // namespace softlab::solver
