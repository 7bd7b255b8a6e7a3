// SPDX-License-Identifier: MIT
// The force budget: what each term of eq. 3.1 (the table of solver/forces/force_terms.hpp:
// body, fluid, volume, gravity) does to each body, and what the colliders do (collision:
// m Δv / dt of the last step's collision phase, the colliders and, with contact_distance > 0,
// other bodies; a point resting on a floor with restitution e feels (1 + e) m g: the response
// undoes the step's fall and returns e of it), so that a run can say which terms a scene feels.
//
// The force terms are evaluated at the world's current state on a shadow copy of each
// body (its own SPH neighbour search and scratch), so measuring never changes a trajectory: a
// run with a budget has the state hash of the same run without one. Only a run that asks for
// a budget pays for it (one extra force evaluation per measured frame, and a copy of the
// velocities around the collision phase).
#pragma once

#include "solver/forces/force_terms.hpp"
#include "solver/kernels/phase_times.hpp"
#include "solver/world/world.hpp"

#include <array>
#include <string_view>
#include <vector>

namespace softlab::inline solver {

// Per body and term: RMS and largest magnitude over the points, and the net force, N.
struct TermStats {
  double rms = 0, max = 0;
  Vec3d net = Vec3d::Zero();
};

template <class Real>
class ForceBudget {
 public:
  // Asks `world` to record each step's collision response.
  explicit ForceBudget(World<Real>& world);
  // Every term of every body at the world's current state.
  void measure(const World<Real>& world);

  [[nodiscard]] std::size_t bodies() const { return shadows_.size(); }
  // Term t of kForceTerms.
  [[nodiscard]] const std::vector<Vec3<Real>>& force(std::size_t body, std::size_t t) const {
    return shadows_[body].f[t];
  }
  [[nodiscard]] const TermStats& stats(std::size_t body, std::size_t t) const { return shadows_[body].stats[t]; }

 private:
  struct Shadow {
    SoftBody<Real> body;
    std::array<std::vector<Vec3<Real>>, kForceTermCount> f;
    std::array<TermStats, kForceTermCount> stats;
  };
  std::vector<Shadow> shadows_;
};

}  // namespace softlab::solver
