// SPDX-License-Identifier: MIT
// The simulation: soft bodies, rigid colliders, an integrator, and the step of seed Fig. 4-20.
#pragma once

#include "solver/collision/body_collision.hpp"
#include "solver/collision/collision.hpp"
#include "solver/forces/pressure_force.hpp"
#include "solver/integrators/integrator.hpp"
#include "solver/kernels/phase_times.hpp"
#include "solver/measures/frame_stats.hpp"
#include "solver/measures/measures.hpp"
#include "solver/model/soft_body.hpp"
#include "solver/scene/scene.hpp"
#include "solver/world/gas_control.hpp"
#include "solver/world/make_body.hpp"

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace softlab::inline solver {

template <class Real>
class World {
 public:
  explicit World(const Scene& scene);
  // A world of bodies built elsewhere (spring chains, tests), each with its own search backend:
  // scene.bodies and scene.backend are not used.
  World(const Scene& scene, std::vector<SoftBody<Real>> bodies);

  // One time step (Fig. 4-20; solver/world/step.cpp), in stages: for each body, the integrator
  // evaluates the composite force 3.1 (neighbours, springs, SPH, pressure, gravity, each term
  // only when it is on) and updates velocities and positions; then collisions are resolved and
  // the state is checked. Throws SimulationError on a blow-up (NaN/Inf or a speed above
  // scene.max_speed).
  void step();

  // scene.substeps steps; frame_times() then holds their summed phase times. Throws
  // SimulationError when a body then encloses less than scene.min_volume of its rest volume.
  void advance_frame();

  [[nodiscard]] FrameStats stats() const;
  [[nodiscard]] const PhaseTimes& frame_times() const { return frame_times_; }
  [[nodiscard]] const PhaseTimes& step_times() const { return step_times_; }  // the latest step
  [[nodiscard]] double time() const { return time_; }
  [[nodiscard]] std::size_t contacts() const { return contacts_; }  // of the latest step
  [[nodiscard]] long long steps() const { return steps_; }
  [[nodiscard]] long long frames() const { return frames_; }
  [[nodiscard]] const Scene& scene() const { return scene_; }
  // Changing a body between steps is allowed: the next step checks its state afresh.
  [[nodiscard]] std::vector<SoftBody<Real>>& bodies() {
    state_checked_ = false;
    return bodies_;
  }
  [[nodiscard]] const std::vector<SoftBody<Real>>& bodies() const { return bodies_; }
  [[nodiscard]] std::span<const Collider<Real>> colliders() const { return colliders_; }

  // The composite force of eq. 3.1 on `body` at state (x, v), written to f.
  void compute_forces(SoftBody<Real>& body, std::span<const Vec3<Real>> x, std::span<const Vec3<Real>> v,
                      std::span<Vec3<Real>> f);

  // When on, each step keeps every point's velocity change in its collision phase (the force
  // budget's collision term; solver/world/force_budget.hpp). Off by default: it costs two copies.
  void record_collision_response(bool on) { record_collisions_ = on; }
  [[nodiscard]] std::span<const Vec3<Real>> collision_dv(std::size_t body) const {
    return body < collision_dv_.size() ? std::span<const Vec3<Real>>(collision_dv_[body])
                                       : std::span<const Vec3<Real>>();
  }

  // FNV-1a over every body's positions and velocities: equal hashes mean bitwise-equal states.
  [[nodiscard]] std::uint64_t state_hash() const;

 private:
  // What rides in the integration's last pass over the points this step (plan_step).
  struct StepPlan {
    bool colliders_in_pass = false;  // the rigid colliders, each point right after its update
    bool check_in_pass = false;      // the state check too
    bool start_checked = false;      // the state at the start of the step passed the last check
  };
  // The step's stages, in order (step.cpp).
  StepPlan plan_step();
  void advance_bodies(const StepPlan& plan);
  void advance_body(std::size_t k, const StepPlan& plan);
  void collide(const StepPlan& plan);
  void check(const StepPlan& plan);
  // Finds each body's first point that is not finite or too fast; report_bad_point then throws
  // SimulationError naming the lowest body's, if any.
  void check_state() const;
  void report_bad_point() const;
  void check_collapse() const;
  void init_controls();
  // springs = false leaves the spring term (3.49) out, for schemes that own it. With `deferred`,
  // the pressure's per-point gather (the last term, gravity in it) is left out of f and held
  // there, for the integration's pass to add point by point (not for a body with caps).
  void forces_into(SoftBody<Real>& body, std::span<const Vec3<Real>> x, std::span<const Vec3<Real>> v,
                   std::span<Vec3<Real>> f, PhaseTimes& times, bool springs = true,
                   PressureGather<Real>* deferred = nullptr, bool x_checked = false);

  Scene scene_;
  std::vector<SoftBody<Real>> bodies_;
  std::vector<Collider<Real>> colliders_;
  std::vector<std::unique_ptr<Integrator<Real>>> integrators_;  // one per body
  std::vector<PhaseTimes> body_times_;
  std::vector<std::string> body_errors_;
  mutable std::vector<std::size_t> bad_point_;    // check_state: each body's first bad point
  std::vector<std::size_t> body_contacts_;        // step: each body's contacts with the colliders
  std::unique_ptr<BodyCollision<Real>> contact_;  // between bodies, when scene.contact_distance > 0
  std::vector<LungState> lungs_;                  // per body (used by lung bodies)
  std::vector<RestHarmonics> rest_harmonics_;     // per body: the undulation measure's rest fit
  Vec3<Real> gravity_;
  PhaseTimes step_times_, frame_times_;
  bool record_collisions_ = false;
  // The bodies' state passed the check at the end of the last step and nothing has changed it
  // since: the step's first force evaluation, at that state, need not check it again.
  bool state_checked_ = false;
  std::vector<std::vector<Vec3<Real>>> collision_dv_;  // per body: Δv of the latest collision phase
  std::size_t contacts_ = 0;
  double time_ = 0;
  long long steps_ = 0, frames_ = 0;
};

}  // namespace softlab::solver
