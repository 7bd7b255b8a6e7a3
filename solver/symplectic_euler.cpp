#include "solver/symplectic_euler.hpp"

#include "solver/parallel.hpp"

namespace softlab {

template <class Real>
void SymplecticEuler<Real>::advance(SoftBody<Real>& body, Real dt, const ForceEval<Real>& eval) {
  eval(body.x, body.v, body.f);
  const Real inv_m = Real(1) / body.point_mass;
  parallel_for_points(body.size(), [&](std::size_t i) {
    body.v[i] += dt * inv_m * body.f[i];
    body.x[i] += dt * body.v[i];
  });
}

template class SymplecticEuler<float>;
template class SymplecticEuler<double>;

}  // namespace softlab
