// SPDX-License-Identifier: MIT
#include "solver/world/world.hpp"

#include "core/errors.hpp"
#include "core/hash.hpp"
#include "solver/forces/force_terms.hpp"
#include "solver/forces/pressure_force.hpp"
#include "solver/forces/sph_force.hpp"
#include "solver/forces/spring_force.hpp"
#include "solver/kernels/parallel.hpp"
#include "solver/measures/measures.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace softlab::inline solver {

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
                              std::span<Vec3<Real>> f, PhaseTimes& times, bool springs, PressureGather<Real>* deferred,
                              bool x_checked) {
  TermCall<Real> call{body, x, v, f, Real(0), static_cast<Real>(scene_.dt), gravity_, std::nullopt, deferred, times};
  call.x_checked = x_checked;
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
