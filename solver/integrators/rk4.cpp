// SPDX-License-Identifier: MIT
#include "solver/integrators/rk4.hpp"

#include "solver/kernels/parallel.hpp"

namespace softlab::inline solver {

template <class Real>
void Rk4<Real>::advance(SoftBody<Real>& body, Real dt, const ForceEval<Real>& eval) {
  const std::size_t n = body.size();
  const Real inv_m = Real(1) / body.point_mass();
  xs_.resize(n);
  vs_.resize(n);
  f_.resize(n);
  kx_.assign(n, Vec3<Real>::Zero());
  kv_.assign(n, Vec3<Real>::Zero());
  // Stage s evaluates at (x + c_s dt k_{s−1}); weights 1, 2, 2, 1.
  const Real c[4] = {0, Real(0.5), Real(0.5), 1};
  const Real w[4] = {1, 2, 2, 1};
  // The previous stage's slopes, zero before the first: Eigen leaves a default Vec3 unset, and
  // 0 · dt · (a NaN left on the heap) would poison the first stage.
  std::vector<Vec3<Real>> dx(n, Vec3<Real>::Zero()), dvel(n, Vec3<Real>::Zero());
  for (int s = 0; s < 4; ++s) {
    parallel_for_points(n, [&](std::size_t i) {
      xs_[i] = body.x[i] + c[s] * dt * dx[i];
      vs_[i] = body.v[i] + c[s] * dt * dvel[i];
    });
    eval(xs_, vs_, f_);
    if (s == 0) body.f = f_;
    parallel_for_points(n, [&](std::size_t i) {
      dx[i] = vs_[i];
      dvel[i] = inv_m * f_[i];
      kx_[i] += w[s] * dx[i];
      kv_[i] += w[s] * dvel[i];
    });
  }
  parallel_for_points(n, [&](std::size_t i) {
    body.x[i] += dt / Real(6) * kx_[i];
    body.v[i] += dt / Real(6) * kv_[i];
  });
}

template class Rk4<float>;
template class Rk4<double>;

}  // namespace softlab::solver
