// SPDX-License-Identifier: MIT
#include "solver/integrators/forward_euler.hpp"

#include "solver/kernels/parallel.hpp"

namespace softlab::inline solver {

template <class Real>
void ForwardEuler<Real>::advance_then(SoftBody<Real>& body, Real dt, const ForceEval<Real>& eval,
                                      const PointBlock& then, const PointBlock& finish) {
  eval(body.x, body.v, body.f);
  const Real inv_m = Real(1) / body.point_mass();
  parallel_for_blocks(body.size(), [&](std::size_t begin, std::size_t end) {
    for_chunks(begin, end, [&](std::size_t b, std::size_t e) {
      if (finish) finish(b, e);
      for (std::size_t i = b; i != e; ++i) {
        body.x[i] += dt * body.v[i];
        body.v[i] += dt * inv_m * body.f[i];
      }
      if (then) then(b, e);
    });
  });
}

template class ForwardEuler<float>;
template class ForwardEuler<double>;

}  // namespace softlab::solver
