// The force budget: what each weighted term of eq. 3.1 does to each body, and what the
// colliders do, so that a run can say which terms a scene actually feels.
//
//   body       α F_body      (springs and damping, eqs. 3.49–3.51)
//   fluid      β F_fluid     (SPH, eqs. 3.52–3.56)
//   volume     γ F_volume    (gas pressure, eq. 3.57)
//   gravity    δ F_gravity   (eq. 3.58)
//   collision  m Δv / dt     of the last step's collision phase (the colliders and, with
//                            contact_distance > 0, other bodies; a point resting on a floor
//                            with restitution e feels (1 + e) m g: the response undoes the
//                            step's fall and returns e of it)
//
// The four force terms are evaluated at the world's current state on a shadow copy of each
// body (its own SPH neighbour search and scratch), so measuring never changes a trajectory: a
// run with a budget has the state hash of the same run without one. Only a run that asks for
// a budget pays for it (one extra force evaluation per measured frame, and a copy of the
// velocities around the collision phase).
#pragma once

#include "solver/measures/phase_times.hpp"
#include "solver/world/world.hpp"

#include <array>
#include <string_view>
#include <vector>

namespace softlab {

enum class ForceTerm { body, fluid, volume, gravity, collision };
inline constexpr std::size_t kForceTermCount = 5;
inline constexpr std::array<std::string_view, kForceTermCount> kForceTermNames{"body", "fluid", "volume",
                                                                               "gravity", "collision"};

// Per body and term: RMS and largest magnitude over the points, and the net force, N.
struct TermStats {
  double rms = 0, max = 0;
  Vec3d net = Vec3d::Zero();
};

// The weight a term carries in a body's eq. 3.1 (collision: 1).
[[nodiscard]] double term_weight(const BodySpec& spec, ForceTerm t);
// The step phases that compute a term (what skipping it would save).
[[nodiscard]] double term_seconds(const PhaseTimes& times, ForceTerm t);

template <class Real>
class ForceBudget {
 public:
  // Asks `world` to record each step's collision response.
  explicit ForceBudget(World<Real>& world);
  // Every term of every body at the world's current state.
  void measure(const World<Real>& world);

  [[nodiscard]] std::size_t bodies() const { return shadows_.size(); }
  [[nodiscard]] const std::vector<Vec3<Real>>& force(std::size_t body, ForceTerm t) const {
    return shadows_[body].f[static_cast<std::size_t>(t)];
  }
  [[nodiscard]] const TermStats& stats(std::size_t body, ForceTerm t) const {
    return shadows_[body].stats[static_cast<std::size_t>(t)];
  }

 private:
  struct Shadow {
    SoftBody<Real> body;
    std::array<std::vector<Vec3<Real>>, kForceTermCount> f;
    std::array<TermStats, kForceTermCount> stats;
  };
  std::vector<Shadow> shadows_;
};

}  // namespace softlab
