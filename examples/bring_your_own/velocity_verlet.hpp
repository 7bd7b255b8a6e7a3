// SPDX-License-Identifier: MIT
// `velocity_verlet`: an integrator of the example's own, kick-drift-kick leapfrog. Half a kick
// with the force at the start of the step, a drift, then half a kick with the force at the new
// positions (and the half-step velocities, for the damping terms).
#pragma once

#include <solver/integrators/integrator.hpp>

#include <vector>

template <class Real>
class VelocityVerlet final : public softlab::Integrator<Real> {
 public:
  [[nodiscard]] std::string_view name() const override { return "velocity_verlet"; }

  void advance(softlab::SoftBody<Real>& body, Real dt, const softlab::ForceEval<Real>& eval) override {
    eval(body.x, body.v, body.f);  // left in body.f: the force at the start of the step
    const Real half = dt / 2 / body.point_mass();
    for (std::size_t i = 0; i < body.size(); ++i) {
      body.v[i] += half * body.f[i];
      body.x[i] += dt * body.v[i];
    }
    end_force_.resize(body.size());
    eval(body.x, body.v, end_force_);
    for (std::size_t i = 0; i < body.size(); ++i) body.v[i] += half * end_force_[i];
  }

 private:
  std::vector<softlab::Vec3<Real>> end_force_;
};
