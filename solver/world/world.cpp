#include "solver/world/world.hpp"

#include "core/errors.hpp"
#include "core/hash.hpp"
#include "solver/forces/force_terms.hpp"
#include "solver/forces/pressure_force.hpp"
#include "solver/forces/sph_force.hpp"
#include "solver/forces/spring_force.hpp"
#include "solver/kernels/parallel.hpp"
#include "solver/kernels/scans.hpp"
#include "solver/measures/measures.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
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
World<Real>::World(const Scene& scene) : scene_(scene), gravity_(scene.gravity.cast<Real>()) {
  for (const BodySpec& spec : scene.bodies) bodies_.push_back(make_soft_body<Real>(spec, scene.backend));
  share_identical_topologies(bodies_);
  for (const ColliderSpec& c : scene.colliders) colliders_.emplace_back(c);
  init_controls();
}

template <class Real>
World<Real>::World(const Scene& scene, std::vector<SoftBody<Real>> bodies)
    : scene_(scene), bodies_(std::move(bodies)), gravity_(scene.gravity.cast<Real>()) {
  for (const ColliderSpec& c : scene.colliders) colliders_.emplace_back(c);
  init_controls();
}

template <class Real>
void World<Real>::init_controls() {
  for (std::size_t k = 0; k < bodies_.size(); ++k)  // per body: schemes keep scratch between calls
    integrators_.push_back(scene_.integrator->make<Real>(scene_.integrator_settings()));
  if (scene_.contact_distance > 0) {
    contact_ = std::make_unique<BodyCollision<Real>>(scene_.contact_distance, scene_.contact_restitution,
                                                     scene_.contact_backend);
    contact_->check_apart(bodies_);
  }
  lungs_.assign(bodies_.size(), LungState{});
  for (const SoftBody<Real>& b : bodies_) rest_harmonics_.push_back(rest_harmonics<Real>(b));
  for (std::size_t k = 0; k < bodies_.size(); ++k) {
    SoftBody<Real>& b = bodies_[k];
    if (b.spec().lung.on) b.gas_n = 0;  // set every frame by advance_lung
    b.gas_n = breathing_gas(b.spec().breathing, k, 0.0, b.gas_n);
  }
}

template <class Real>
void World<Real>::compute_forces(SoftBody<Real>& body, std::span<const Vec3<Real>> x, std::span<const Vec3<Real>> v,
                                 std::span<Vec3<Real>> f) {
  forces_into(body, x, v, f, step_times_);
}

// F_i = α F_body + β F_fluid + γ F_volume + δ F_gravity (3.1), term by term from the table
// (solver/forces/force_terms.hpp, which says how the passes share their work).
template <class Real>
void World<Real>::forces_into(SoftBody<Real>& body, std::span<const Vec3<Real>> x, std::span<const Vec3<Real>> v,
                              std::span<Vec3<Real>> f, PhaseTimes& times, bool springs,
                              PressureGather<Real>* deferred) {
  TermCall<Real> call{body, x, v, f, Real(0), static_cast<Real>(scene_.dt), gravity_, std::nullopt, deferred, times};
  std::array<bool, kForceTermCount> runs{};
  std::size_t last_pass = kForceTermCount, constant = kForceTermCount;
  for (std::size_t t = 0; t < kForceTermCount; ++t) {
    const ForceTermInfo& term = kForceTerms[t];
    runs[t] =
        term.kind != TermKind::response && term.active(body.spec(), body.gas_n) && (springs || !term.owned_by_scheme);
    if (runs[t] && term.kind == TermKind::pass) last_pass = t;
    if (runs[t] && term.kind == TermKind::constant) constant = t;
  }
  const auto weight = [&](std::size_t t) { return static_cast<Real>(term_weight(body.spec(), t)); };
  std::optional<Vec3<Real>> plus;  // the constant term's force, for the last pass to add
  if (constant < kForceTermCount) {
    call.weight = weight(constant);
    plus = kForceTerms[constant].template constant<Real>()(call);
  }
  const bool fused = plus && last_pass < kForceTermCount && kForceTerms[last_pass].takes_constant(*body.shape);
  if (!runs[0]) {  // the first pass, which would have overwritten f, is the scheme's own
    ScopedTimer t(times, kForceTerms[0].phases[0]);
    parallel_for_points(f.size(), [f](std::size_t i) { f[i].setZero(); });
  }
  for (std::size_t t = 0; t < kForceTermCount; ++t) {
    if (!runs[t] || kForceTerms[t].kind != TermKind::pass) continue;
    call.weight = weight(t);
    call.plus = fused && t == last_pass ? plus : std::nullopt;
    kForceTerms[t].template pass<Real>()(call);
  }
  if (plus && !fused) {
    call.weight = weight(constant);
    call.plus = std::nullopt;
    kForceTerms[constant].template pass<Real>()(call);
  }
}

template <class Real>
void World<Real>::step() {
  step_times_ = {};
  const auto start = std::chrono::steady_clock::now();
  const Real dt = static_cast<Real>(scene_.dt);
  const std::size_t nb = bodies_.size();
  // Bodies are independent until the collision phase, so they advance side by side (many small
  // bodies, like the space blobs, have too few points each for the per-point loops to split).
  // Each has its own integrator and timers, and an error is reported for the lowest body index:
  // the outcome does not depend on which thread ran which body.
  body_times_.assign(nb, PhaseTimes{});
  body_errors_.assign(nb, std::string());
  // The rigid colliders and the state check look at each point alone, so they can ride in the
  // integration's last pass over the points, each point meeting them right after its update, as
  // it would in passes of their own: the colliders unless one needs all the points at once, the
  // collision response is recorded or the scheme has no such pass; the check unless contacts
  // between bodies come after the colliders. Every body has the scene's scheme: all or none fuse.
  const std::span<const Collider<Real>> colliders(colliders_);
  const bool fused = !record_collisions_ && responds_per_point(colliders) &&
                     std::all_of(integrators_.begin(), integrators_.end(),
                                 [](const auto& integrator) { return integrator->fuses_point_pass(); });
  const bool fuse_check = fused && !contact_;
  body_contacts_.assign(nb, 0);
  bad_point_.assign(nb, kNoPoint);
  const auto advance_body = [&](std::size_t k) {
    SoftBody<Real>& body = bodies_[k];
    PhaseTimes& times = body_times_[k];
    body.gas_n = breathing_gas(body.spec().breathing, k, time_, body.gas_n);
    Integrator<Real>& integrator = *integrators_[k];
    const bool springs = !integrator.owns_springs();
    PressureGather<Real> pressure_gather;  // a scheme with one point pass runs it there (forces_into)
    PressureGather<Real>* deferred = integrator.fuses_point_pass() && body.caps().empty() ? &pressure_gather : nullptr;
    const ForceEval<Real> eval = [&](std::span<const Vec3<Real>> x, std::span<const Vec3<Real>> v,
                                     std::span<Vec3<Real>> f) { forces_into(body, x, v, f, times, springs, deferred); };
    const PointBlock finish = [&](std::size_t b, std::size_t e) { pressure_gather(body.f, b, e); };
    // A count and a lowest index: the same whichever thread adds which block.
    std::atomic<std::size_t> contacts{0}, bad{kNoPoint};
    const PointBlock then = point_tests(body, colliders, fuse_check ? &scene_.max_speed : nullptr, contacts, bad);
    const auto t0 = std::chrono::steady_clock::now();
    try {
      if (integrator.fuses_point_pass())
        integrator.advance_then(body, dt, eval, fused ? then : PointBlock{}, deferred ? finish : PointBlock{});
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
  };
  if (nb == 1)
    advance_body(0);
  else
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nb, 1), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t k = r.begin(); k != r.end(); ++k) advance_body(k);
    });
  for (std::size_t k = 0; k < nb; ++k) {
    if (!body_errors_[k].empty()) throw SimulationError(body_errors_[k]);
    step_times_ += body_times_[k];
  }
  collide(fused);
  ++steps_;
  time_ = static_cast<double>(steps_) * scene_.dt;
  {
    ScopedTimer t(step_times_, Phase::check);
    // A blow-up throws: its frame is not written, so its times need not be kept.
    if (fuse_check)
      report_bad_point();
    else
      check_state();
  }
  step_times_[Phase::step] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  frame_times_ += step_times_;
}

// The colliders (unless they rode in the integration's pass: `fused`), then contacts between bodies.
template <class Real>
void World<Real>::collide(bool fused) {
  const std::size_t nb = bodies_.size();
  ScopedTimer t(step_times_, Phase::collide);
  if (record_collisions_) {
    collision_dv_.resize(nb);
    for (std::size_t k = 0; k < nb; ++k) collision_dv_[k] = bodies_[k].v;
  }
  if (fused)
    contacts_ = std::accumulate(body_contacts_.begin(), body_contacts_.end(), std::size_t(0));
  else
    contacts_ = resolve_collisions<Real>(bodies_, std::span<const Collider<Real>>(colliders_));
  if (contact_) contacts_ += contact_->resolve(bodies_);
  if (record_collisions_)
    for (std::size_t k = 0; k < nb; ++k)
      for (std::size_t i = 0; i < bodies_[k].size(); ++i) collision_dv_[k][i] = bodies_[k].v[i] - collision_dv_[k][i];
}

template <class Real>
void World<Real>::advance_frame() {
  frame_times_ = {};
  for (std::size_t k = 0; k < bodies_.size(); ++k)
    if (bodies_[k].spec().lung.on)
      advance_lung(bodies_[k], lungs_[k], frames_ + 1,
                   static_cast<double>(body_volume<Real>(bodies_[k], bodies_[k].x)));
  for (int s = 0; s < scene_.substeps; ++s) step();
  ++frames_;
  if (scene_.min_volume > 0) check_collapse();
}

// A body squeezed to a fraction of its volume (the seed's printed SPH form does this) has every
// point within h of every other: the SPH pairs grow as n², so the run stops instead of crawling.
template <class Real>
void World<Real>::check_collapse() const {
  for (const SoftBody<Real>& b : bodies_) {
    if (!(b.rest_volume() > 0)) continue;  // a flat sheet has no volume to lose
    const double ratio = static_cast<double>(body_volume<Real>(b, b.x)) / static_cast<double>(b.rest_volume());
    if (ratio >= scene_.min_volume) continue;
    std::ostringstream msg;
    msg << "collapse at frame " << frames_ << " (step " << steps_ << ", t = " << time_ << " s): body '" << b.spec().name
        << "' encloses " << ratio << " of its rest volume, below simulation.min_volume = " << scene_.min_volume;
    throw SimulationError(msg.str());
  }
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

template <class Real>
FrameStats World<Real>::stats() const {
  double kinetic = 0, springs = 0, enclosed = 0, bbox = 0, mass = 0, roughness = 0, shape = 0, gas = 0, target = 0;
  double wave_amplitude = 0, wave_length = 0;
  std::size_t waving = 0;  // bodies with a wavelength
  double lowest = std::numeric_limits<double>::infinity();
  Vec3d com = Vec3d::Zero();
  std::size_t inside = 0, leaked = 0;
  for (const SoftBody<Real>& b : bodies_) {
    const double m = b.point_mass();
    kinetic += 0.5 * m * deterministic_sum(b.size(), 0.0, [&](std::size_t i) {
                 return static_cast<double>(b.v[i].squaredNorm());
               });
    springs += spring_energy<Real>(b, b.x);
    enclosed += static_cast<double>(body_volume<Real>(b, b.x));
    bbox += static_cast<double>(bounding_box_volume<Real>(b.x));
    com += m * deterministic_sum(b.size(), Vec3d(Vec3d::Zero()),
                                 [&](std::size_t i) { return Vec3d(b.x[i].template cast<double>()); });
    mass += m * static_cast<double>(b.size());
    for (const auto& p : b.x) lowest = std::min(lowest, static_cast<double>(p.y()));
    roughness += surface_roughness<Real>(b) / static_cast<double>(bodies_.size());
    shape += shape_change<Real>(b) / static_cast<double>(bodies_.size());
    const Undulation u = undulation<Real>(b, rest_harmonics_[&b - bodies_.data()]);
    wave_amplitude += u.amplitude / static_cast<double>(bodies_.size());
    if (u.wavelength > 0) wave_length += u.wavelength, ++waving;
    inside += points_inside_walls<Real>(b, colliders_);
    leaked += points_leaked<Real>(b, colliders_);
    gas += b.gas_n;
  }
  for (std::size_t k = 0; k < bodies_.size(); ++k)
    if (bodies_[k].spec().lung.on) target += lungs_[k].target * static_cast<double>(bodies_[k].rest_volume());
  if (mass > 0) com /= mass;
  FrameStats s;
  s[Measure::time] = time_;
  s[Measure::kinetic_energy] = kinetic;
  s[Measure::spring_energy] = springs;
  s[Measure::enclosed_volume] = enclosed;
  s[Measure::bbox_volume] = bbox;
  s[Measure::com_x] = com.x();
  s[Measure::com_y] = com.y();
  s[Measure::com_z] = com.z();
  s[Measure::lowest_y] = lowest;
  s[Measure::contacts] = static_cast<double>(contacts_);
  s[Measure::roughness] = roughness;
  s[Measure::inside_walls] = static_cast<double>(inside);
  s[Measure::leaked] = static_cast<double>(leaked);
  s[Measure::gas_N] = gas;
  s[Measure::target_volume] = target;
  s[Measure::shape_change] = shape;
  s[Measure::undulation] = wave_amplitude;
  s[Measure::wavelength] = waving ? wave_length / static_cast<double>(waving) : 0.0;
  double iterations = 0;
  for (const auto& integrator : integrators_) iterations += integrator->last_iterations();
  s[Measure::solver_iterations] = iterations;
  return s;
}

template <class Real>
std::uint64_t World<Real>::state_hash() const {
  std::uint64_t h = kFnvOffset;
  const auto mix = [&h](const void* data, std::size_t bytes) { h = fnv1a(data, bytes, h); };
  for (const SoftBody<Real>& b : bodies_) {  // in the user's numbering: the stored order is ours
    const std::vector<Vec3<Real>> x = b.in_user_order(b.x), v = b.in_user_order(b.v);
    mix(x.data(), x.size() * sizeof(Vec3<Real>));
    mix(v.data(), v.size() * sizeof(Vec3<Real>));
  }
  return h;
}

template class World<float>;
template class World<double>;

}  // namespace softlab::solver
