// SPDX-License-Identifier: MIT
#include "solver/integrators/simplified_implicit.hpp"

#include "solver/kernels/parallel.hpp"

namespace softlab::inline solver {

template <class Real>
void SimplifiedImplicit<Real>::advance(SoftBody<Real>& body, Real dt, const ForceEval<Real>& eval) {
  eval(body.x, body.v, body.f);
  const Real k = effective_stiffness(body), m = body.point_mass();
  parallel_for_points(body.size(), [&](std::size_t i) {
    const Real fn = body.f[i].norm();
    Vec3<Real> dv = Vec3<Real>::Zero();
    if (fn > Real(0)) {
      const Real n_i = static_cast<Real>(body.springs_at(i));
      dv = body.f[i] * dt * (fn + k * dt * n_i * body.dv_prev[i].norm()) / (fn * (m + k * dt * dt * n_i));  // 3.74
    }
    body.v[i] += dv;
    body.x[i] += dt * body.v[i];
    body.dv_prev[i] = dv;
  });
}

template class SimplifiedImplicit<float>;
template class SimplifiedImplicit<double>;

}  // namespace softlab::solver
