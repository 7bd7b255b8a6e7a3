// SPDX-License-Identifier: MIT
// Classical fourth-order Runge–Kutta on (p, v), four force evaluations per step. Used as the
// small-step reference the accuracy lab measures the other schemes against.
#pragma once

#include "solver/integrators/integrator.hpp"

namespace softlab::inline solver {

template <class Real>
class Rk4 final : public Integrator<Real> {
 public:
  [[nodiscard]] std::string_view name() const override { return "rk4"; }
  void advance(SoftBody<Real>& body, Real dt, const ForceEval<Real>& eval) override;

 private:
  std::vector<Vec3<Real>> xs_, vs_, f_, kx_, kv_;
};

}  // namespace softlab::solver
