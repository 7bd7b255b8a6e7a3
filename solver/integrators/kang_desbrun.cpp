// SPDX-License-Identifier: MIT
#include "solver/integrators/kang_desbrun.hpp"

#include "solver/kernels/parallel.hpp"

namespace softlab::inline solver {

template <class Real>
void KangDesbrun<Real>::advance(SoftBody<Real>& body, Real dt, const ForceEval<Real>& eval) {
  eval(body.x, body.v, body.f);
  const Real k = effective_stiffness(body), m = body.point_mass();
  const Real kh2 = k * dt * dt;
  dv_.resize(body.size());
  parallel_for_points(body.size(), [&](std::size_t i) {
    Vec3<Real> sum = Vec3<Real>::Zero();
    for (Index e : body.topology().point_edges.row(i)) {
      const auto [a, b] = body.topology().edges[e];
      sum += body.dv_prev[a == i ? b : a];
    }
    const Real n_i = static_cast<Real>(body.springs_at(i));
    dv_[i] = (body.f[i] * dt + kh2 * sum) / (m + kh2 * n_i);  // 3.70
  });
  parallel_for_points(body.size(), [&](std::size_t i) {
    body.v[i] += dv_[i];
    body.x[i] += dt * body.v[i];
    body.dv_prev[i] = dv_[i];
  });
}

template class KangDesbrun<float>;
template class KangDesbrun<double>;

}  // namespace softlab::solver
