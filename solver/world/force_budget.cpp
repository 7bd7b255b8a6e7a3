// SPDX-License-Identifier: MIT
#include "solver/world/force_budget.hpp"

#include "core/errors.hpp"

#include <cmath>

namespace softlab::inline solver {

template <class Real>
ForceBudget<Real>::ForceBudget(World<Real>& world) {
  world.record_collision_response(true);
  for (const SoftBody<Real>& b : world.bodies()) {
    Shadow s;
    s.body.settings = b.settings;  // immutable, shared: only the state is copied, in measure()
    s.body.shape = b.shape;
    if (b.spec().weights.beta > 0)  // the body's own search: its backend and its options
      s.body.search = b.settings->backend->template make<Real>(b.settings->search_options);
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
    sb.gas_n = b.gas_n;  // the state: the gas amount (breathing changes it), positions, velocities
    sb.x = b.x;
    sb.v = b.v;
    for (auto& f : s.f) f.assign(b.size(), V3::Zero());
    PhaseTimes unused;  // the budget's evaluations are not the step's
    for (std::size_t t = 0; t < kForceTermCount; ++t) {
      const ForceTermInfo& term = kForceTerms[t];
      if (term.kind == TermKind::response || !term.active(b.spec(), b.gas_n)) continue;
      const TermCall<Real> call{sb, sb.x, sb.v,         s.f[t],  static_cast<Real>(term_weight(b.spec(), t)),
                                dt, g,    std::nullopt, nullptr, unused};
      try {
        term.template pass<Real>()(call);
      } catch (const SimulationError&) {  // V <= 0 for the gas: the next step stops the run and says so
      }
    }
    const std::span<const V3> dv = world.collision_dv(k);
    std::vector<V3>& fc = s.f[term_index("collision")];
    for (std::size_t i = 0; i < dv.size() && i < fc.size(); ++i) fc[i] = b.point_mass() * dv[i] / dt;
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

}  // namespace softlab::solver
