#include "solver/forward_euler.hpp"

#include "solver/parallel.hpp"

namespace softlab {

template <class Real>
void ForwardEuler<Real>::advance(SoftBody<Real>& body, Real dt, const ForceEval<Real>& eval) {
  eval(body.x, body.v, body.f);
  const Real inv_m = Real(1) / body.point_mass;
  parallel_for_points(body.size(), [&](std::size_t i) {
    body.x[i] += dt * body.v[i];
    body.v[i] += dt * inv_m * body.f[i];
  });
}

template class ForwardEuler<float>;
template class ForwardEuler<double>;

}  // namespace softlab
