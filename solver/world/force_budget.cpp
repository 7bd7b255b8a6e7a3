#include "solver/world/force_budget.hpp"

#include "core/errors.hpp"
#include "solver/forces/gravity_force.hpp"
#include "solver/forces/pressure_force.hpp"
#include "solver/forces/sph_force.hpp"
#include "solver/forces/spring_force.hpp"

#include <cmath>

namespace softlab {

double term_weight(const BodySpec& spec, ForceTerm t) {
  switch (t) {
    case ForceTerm::body: return spec.weights.alpha;
    case ForceTerm::fluid: return spec.weights.beta;
    case ForceTerm::volume: return spec.weights.gamma;
    case ForceTerm::gravity: return spec.weights.delta;
    case ForceTerm::collision: return 1.0;
  }
  return 0.0;
}

double term_seconds(const PhaseTimes& t, ForceTerm term) {
  switch (term) {
    case ForceTerm::body: return t[Phase::spring];
    case ForceTerm::fluid: return t[Phase::neighbors] + t[Phase::sph];
    case ForceTerm::volume: return t[Phase::pressure];
    case ForceTerm::gravity: return t[Phase::gravity];
    case ForceTerm::collision: return t[Phase::collide];
  }
  return 0.0;
}

template <class Real>
ForceBudget<Real>::ForceBudget(World<Real>& world) {
  world.record_collision_response(true);
  for (const SoftBody<Real>& b : world.bodies()) {
    Shadow s;
    s.body.spec = b.spec;
    s.body.shape = b.shape;
    s.body.rest_length = b.rest_length;
    s.body.point_mass = b.point_mass;
    s.body.rest_density = b.rest_density;
    s.body.rest_volume = b.rest_volume;
    s.body.x0 = b.x0;
    if (b.spec.weights.beta > 0) s.body.search = neighbors::make_neighbor_search<Real>(world.scene().backend);
    shadows_.push_back(std::move(s));
  }
}

template <class Real>
void ForceBudget<Real>::measure(const World<Real>& world) {
  using V3 = Vec3<Real>;
  const Real dt = static_cast<Real>(world.scene().dt);
  const V3 g = world.scene().gravity.template cast<Real>();
  for (std::size_t k = 0; k < shadows_.size(); ++k) {
    const SoftBody<Real>& b = world.bodies()[k];
    Shadow& s = shadows_[k];
    SoftBody<Real>& sb = s.body;
    sb.spec = b.spec;  // the gas amount changes while breathing
    sb.x = b.x;
    sb.v = b.v;
    const Weights& w = b.spec.weights;
    for (auto& f : s.f) f.assign(b.size(), V3::Zero());
    const auto term = [&](ForceTerm t) { return std::span<V3>(s.f[static_cast<std::size_t>(t)]); };
    set_spring_forces<Real>(sb, sb.x, sb.v, static_cast<Real>(w.alpha), dt, term(ForceTerm::body));
    if (w.beta > 0) {
      find_sph_neighbors<Real>(sb, sb.x);
      compute_sph_density<Real>(sb, sb.x);
      accumulate_sph_forces<Real>(sb, sb.x, sb.v, static_cast<Real>(w.beta), term(ForceTerm::fluid));
    }
    if (w.gamma > 0 && b.spec.pressure_n > 0) {
      try {
        accumulate_pressure_forces<Real>(sb, sb.x, static_cast<Real>(w.gamma), term(ForceTerm::volume));
      } catch (const SimulationError&) {  // V <= 0: the next step stops the run and says so
      }
    }
    if (w.delta > 0) accumulate_gravity_forces<Real>(sb, g, static_cast<Real>(w.delta), term(ForceTerm::gravity));
    const std::span<const V3> dv = world.collision_dv(k);
    std::vector<V3>& fc = s.f[static_cast<std::size_t>(ForceTerm::collision)];
    for (std::size_t i = 0; i < dv.size() && i < fc.size(); ++i) fc[i] = b.point_mass * dv[i] / dt;
    for (std::size_t t = 0; t < kForceTermCount; ++t) {
      TermStats st;
      double sum2 = 0;
      for (const V3& f : s.f[t]) {
        const Vec3d fd = f.template cast<double>();
        sum2 += fd.squaredNorm();
        st.max = std::max(st.max, fd.norm());
        st.net += fd;
      }
      st.rms = b.size() ? std::sqrt(sum2 / double(b.size())) : 0.0;
      s.stats[t] = st;
    }
  }
}

template class ForceBudget<float>;
template class ForceBudget<double>;

}  // namespace softlab
