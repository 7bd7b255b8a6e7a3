// SPDX-License-Identifier: MIT
// One time step of the world (seed Fig. 4-20) in named stages, as Box2D's solver runs its
// stages: plan what rides in the integration's pass, advance every body (the composite force
// 3.1 and the scheme's update), collide, check. Each stage is timed under its phases.
#include "core/errors.hpp"
#include "solver/kernels/parallel.hpp"
#include "solver/kernels/scans.hpp"
#include "solver/world/world.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <limits>
#include <numeric>
#include <optional>
#include <sstream>

namespace softlab::inline solver {

namespace {

constexpr std::size_t kNoPoint = std::numeric_limits<std::size_t>::max();

// The lowest point of [begin, end) that is not finite or moves faster than max_speed; kNoPoint
// if there is none. box, when given, bounds those points (solver/kernels/scans.hpp).
template <class Real>
std::size_t first_bad_point(const SoftBody<Real>& b, std::size_t begin, std::size_t end, double max_speed,
                            const PointBox<Real>* box = nullptr) {
  const Real max_v2 = static_cast<Real>(max_speed * max_speed);
  const Real loose_v2 = max_v2 * Real(0.999);  // below it, no rounding can make a speed exceed max_v2
  // A finite box whose largest velocity components pass the loose speed test bounds points that
  // all pass it (PointBox): no bad point.
  if (box && box->finite) {
    const Real* m = box->v_max;
    if (m[0] * m[0] + m[1] * m[1] + m[2] * m[2] <= loose_v2) return kNoPoint;
  }
  // Else first two sweeps without a branch per point: a coordinate times 0 is 0 when it is finite
  // (NaN otherwise), and a velocity that is not finite fails the speed test, which is looser than
  // the exact one below; so a block both sweeps pass has no bad point. The exact test then finds
  // the first, if any.
  const Real* x = scalars(std::span<const Vec3<Real>>(b.x)) + 3 * begin;
  const Real* v = scalars(std::span<const Vec3<Real>>(b.v)) + 3 * begin;
  const bool suspect = count_where(3 * (end - begin), [&](std::size_t k) { return !(x[k] * 0 == Real(0)); }) > 0 ||
                       count_where(end - begin, [&](std::size_t i) {
                         const Real* p = v + 3 * i;
                         return !(p[0] * p[0] + p[1] * p[1] + p[2] * p[2] <= loose_v2);
                       }) > 0;
  if (!suspect) return kNoPoint;
  for (std::size_t j = begin; j != end; ++j)
    if (!b.x[j].allFinite() || !b.v[j].allFinite() || !(b.v[j].squaredNorm() <= max_v2)) return j;
  return kNoPoint;
}

// a = min(a, value): the lowest index that blocks on any threads find.
void lower_to(std::atomic<std::size_t>& a, std::size_t value) {
  std::size_t seen = a.load(std::memory_order_relaxed);
  while (value < seen && !a.compare_exchange_weak(seen, value, std::memory_order_relaxed)) {
  }
}

// What a block of points [begin, end) meets right after its update, in the integration's pass:
// the colliders (adding to contacts), then the state check when max_speed is given (lowering bad
// to its first bad point). The block's bounds serve both tests, the check's only if no collider
// moved a point. A block without contacts leaves the shared count alone, so that its cache line
// stays on one core.
template <class Real>
PointBlock point_tests(SoftBody<Real>& body, std::span<const Collider<Real>> colliders, const double* max_speed,
                       std::atomic<std::size_t>& contacts, std::atomic<std::size_t>& bad) {
  if (colliders.empty() && !max_speed) return [](std::size_t, std::size_t) {};
  return [&body, colliders, max_speed, &contacts, &bad](std::size_t begin, std::size_t end) {
    const std::optional<PointBox<Real>> box =
        point_box(scalars(std::span<const Vec3<Real>>(body.x)) + 3 * begin,
                  scalars(std::span<const Vec3<Real>>(body.v)) + 3 * begin, end - begin);
    const PointBox<Real>* bounds = box ? &*box : nullptr;
    const std::size_t hits = resolve_collisions(body, colliders, begin, end, bounds);
    if (hits > 0) contacts.fetch_add(hits, std::memory_order_relaxed);
    if (max_speed) lower_to(bad, first_bad_point(body, begin, end, *max_speed, hits == 0 ? bounds : nullptr));
  };
}

}  // namespace

template <class Real>
void World<Real>::step() {
  step_times_ = {};
  const auto start = std::chrono::steady_clock::now();
  const StepPlan plan = plan_step();
  advance_bodies(plan);
  collide(plan);
  ++steps_;
  time_ = static_cast<double>(steps_) * scene_.dt;
  check(plan);
  step_times_[Phase::step] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  frame_times_ += step_times_;
}

// The rigid colliders and the state check look at each point alone, so they can ride in the
// integration's last pass over the points, each point meeting them right after its update, as
// it would in passes of their own: the colliders unless one needs all the points at once, the
// collision response is recorded or the scheme has no such pass; the check unless contacts
// between bodies come after the colliders. Every body has the scene's scheme: all or none fuse.
template <class Real>
typename World<Real>::StepPlan World<Real>::plan_step() {
  StepPlan plan;
  plan.colliders_in_pass = !record_collisions_ && responds_per_point(std::span<const Collider<Real>>(colliders_)) &&
                           std::all_of(integrators_.begin(), integrators_.end(),
                                       [](const auto& integrator) { return integrator->fuses_point_pass(); });
  plan.check_in_pass = plan.colliders_in_pass && !contact_;
  plan.start_checked = state_checked_;  // each state is checked once: at the end of its step
  state_checked_ = false;
  return plan;
}

// Bodies are independent until the collision stage, so they advance side by side (many small
// bodies, like the space blobs, have too few points each for the per-point loops to split).
// Each has its own integrator and timers, and an error is reported for the lowest body index:
// the outcome does not depend on which thread ran which body.
template <class Real>
void World<Real>::advance_bodies(const StepPlan& plan) {
  const std::size_t nb = bodies_.size();
  body_times_.assign(nb, PhaseTimes{});
  body_errors_.assign(nb, std::string());
  body_contacts_.assign(nb, 0);
  bad_point_.assign(nb, kNoPoint);
  if (nb == 1)
    advance_body(0, plan);
  else
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nb, 1), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t k = r.begin(); k != r.end(); ++k) advance_body(k, plan);
    });
  for (std::size_t k = 0; k < nb; ++k) {
    if (!body_errors_[k].empty()) throw SimulationError(body_errors_[k]);
    step_times_ += body_times_[k];
  }
}

// One body's forces and update. The integrator asks for the composite force (eval) at the states
// it needs; a scheme with one last pass over the points also runs in it the gas term's per-point
// gather before each block's update (finish) and the colliders and the check after it (then).
template <class Real>
void World<Real>::advance_body(std::size_t k, const StepPlan& plan) {
  SoftBody<Real>& body = bodies_[k];
  PhaseTimes& times = body_times_[k];
  body.gas_n = breathing_gas(body.spec().breathing, k, time_, body.gas_n);
  Integrator<Real>& integrator = *integrators_[k];
  const bool springs = !integrator.owns_springs();
  PressureGather<Real> pressure_gather;  // a scheme with one point pass runs it there (forces_into)
  PressureGather<Real>* deferred = integrator.fuses_point_pass() && body.caps().empty() ? &pressure_gather : nullptr;
  bool first = true;  // a scheme's first evaluation is at the start of the step
  const ForceEval<Real> eval = [&](std::span<const Vec3<Real>> x, std::span<const Vec3<Real>> v,
                                   std::span<Vec3<Real>> f) {
    const bool checked = first && plan.start_checked && x.data() == body.x.data();
    first = false;
    forces_into(body, x, v, f, times, springs, deferred, checked);
  };
  const PointBlock finish = [&](std::size_t b, std::size_t e) { pressure_gather(body.f, b, e); };
  // A count and a lowest index: the same whichever thread adds which block.
  std::atomic<std::size_t> contacts{0}, bad{kNoPoint};
  const PointBlock then = point_tests(body, std::span<const Collider<Real>>(colliders_),
                                      plan.check_in_pass ? &scene_.max_speed : nullptr, contacts, bad);
  const auto t0 = std::chrono::steady_clock::now();
  try {
    const Real dt = static_cast<Real>(scene_.dt);
    if (integrator.fuses_point_pass())
      integrator.advance_then(body, dt, eval, plan.colliders_in_pass ? then : PointBlock{},
                              deferred ? finish : PointBlock{});
    else
      integrator.advance(body, dt, eval);
  } catch (const SimulationError& e) {  // an undefined quantity inside a force: say when
    std::ostringstream msg;
    msg << "stopped at frame " << frames_ + 1 << " (step " << steps_ + 1 << ", t = " << time_ << " s): " << e.what();
    body_errors_[k] = msg.str();
  }
  const double advance = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  times[Phase::integrate] += advance - times.forces();
  body_contacts_[k] = contacts.load();
  bad_point_[k] = bad.load();
}

// The colliders (unless they rode in the integration's pass: `fused`), then contacts between bodies.
template <class Real>
void World<Real>::collide(const StepPlan& plan) {
  const std::size_t nb = bodies_.size();
  ScopedTimer t(step_times_, Phase::collide);
  if (record_collisions_) {
    collision_dv_.resize(nb);
    for (std::size_t k = 0; k < nb; ++k) collision_dv_[k] = bodies_[k].v;
  }
  if (plan.colliders_in_pass)
    contacts_ = std::accumulate(body_contacts_.begin(), body_contacts_.end(), std::size_t(0));
  else
    contacts_ = resolve_collisions<Real>(bodies_, std::span<const Collider<Real>>(colliders_));
  if (contact_) contacts_ += contact_->resolve(bodies_);
  if (record_collisions_)
    for (std::size_t k = 0; k < nb; ++k)
      for (std::size_t i = 0; i < bodies_[k].size(); ++i) collision_dv_[k][i] = bodies_[k].v[i] - collision_dv_[k][i];
}

// A blow-up throws: its frame is not written, so its times need not be kept.
template <class Real>
void World<Real>::check(const StepPlan& plan) {
  {
    ScopedTimer t(step_times_, Phase::check);
    if (plan.check_in_pass)
      report_bad_point();
    else
      check_state();
  }
  state_checked_ = true;
}

template <class Real>
void World<Real>::check_state() const {
  bad_point_.resize(bodies_.size());
  parallel_for_bodies(bodies_.size(), [&](std::size_t k) {
    const SoftBody<Real>& b = bodies_[k];
    // Each body's lowest offending index, whatever the thread count; bodies side by side.
    bad_point_[k] = tbb::parallel_reduce(
        tbb::blocked_range<std::size_t>(0, b.size(), kPointGrain), kNoPoint,
        [&](const tbb::blocked_range<std::size_t>& r, std::size_t found) {
          return found <= r.begin() ? found : std::min(found, first_bad_point(b, r.begin(), r.end(), scene_.max_speed));
        },
        [](std::size_t a, std::size_t c) { return std::min(a, c); });
  });
  report_bad_point();
}

template <class Real>
void World<Real>::report_bad_point() const {
  for (std::size_t k = 0; k < bodies_.size(); ++k) {  // the lowest body that has one
    const std::size_t bad = bad_point_[k];
    if (bad == kNoPoint) continue;
    const SoftBody<Real>& b = bodies_[k];
    std::ostringstream msg;
    // The point by the mesh's own number: the body is stored renumbered.
    msg << "blow-up at frame " << frames_ + 1 << " (step " << steps_ << ", t = " << time_ << " s): body '"
        << b.spec().name << "' point " << b.user_point(bad) << ": ";
    if (!b.x[bad].allFinite())
      msg << "position is not finite (" << b.x[bad].transpose() << ")";
    else if (!b.v[bad].allFinite())
      msg << "velocity is not finite (" << b.v[bad].transpose() << ")";
    else
      msg << "speed " << b.v[bad].norm() << " m/s exceeds max_speed " << scene_.max_speed
          << " m/s (reduce dt or stiffness, or raise simulation.max_speed)";
    throw SimulationError(msg.str());
  }
}

template class World<float>;
template class World<double>;

}  // namespace softlab::solver
