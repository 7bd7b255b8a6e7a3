// SPDX-License-Identifier: MIT
#include "solver/integrators/symplectic_euler.hpp"

#include "solver/kernels/parallel.hpp"

namespace softlab::inline solver {

namespace {

// v += (dt/m) f, then x += dt v, on the coordinates [begin, end) (three per point): the vector
// expression per point, written over plain arrays so that it vectorises across points.
template <class Real>
void update(Real* __restrict x, Real* __restrict v, const Real* __restrict f, Real dt_over_m, Real dt,
            std::size_t begin, std::size_t end) {
  for (std::size_t k = begin; k < end; ++k) {
    v[k] += dt_over_m * f[k];
    x[k] += dt * v[k];
  }
}

}  // namespace

template <class Real>
void SymplecticEuler<Real>::advance_then(SoftBody<Real>& body, Real dt, const ForceEval<Real>& eval,
                                         const PointBlock& then, const PointBlock& finish) {
  eval(body.x, body.v, body.f);
  const Real inv_m = Real(1) / body.point_mass();
  const Real dt_over_m = dt * inv_m;
  Real* x = scalars(std::span(body.x));
  Real* v = scalars(std::span(body.v));
  const Real* f = scalars(std::span<const Vec3<Real>>(body.f));
  parallel_for_blocks(body.size(), [&](std::size_t begin, std::size_t end) {
    if (!then && !finish) return update(x, v, f, dt_over_m, dt, 3 * begin, 3 * end);
    for_chunks(begin, end, [&](std::size_t b, std::size_t e) {
      if (finish) finish(b, e);
      update(x, v, f, dt_over_m, dt, 3 * b, 3 * e);
      if (then) then(b, e);
    });
  });
}

template class SymplecticEuler<float>;
template class SymplecticEuler<double>;

}  // namespace softlab::solver
