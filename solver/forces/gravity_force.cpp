// SPDX-License-Identifier: MIT
#include "solver/forces/gravity_force.hpp"

#include "solver/kernels/parallel.hpp"

namespace softlab::inline solver {

template <class Real>
void accumulate_gravity_forces(const SoftBody<Real>& body, const Vec3<Real>& g, Real weight, std::span<Vec3<Real>> f) {
  const Vec3<Real> fg = gravity_force(body, g, weight);
  parallel_for_points(f.size(), [&](std::size_t i) { f[i] += fg; });
}

template void accumulate_gravity_forces<float>(const SoftBody<float>&, const Vec3<float>&, float,
                                               std::span<Vec3<float>>);
template void accumulate_gravity_forces<double>(const SoftBody<double>&, const Vec3<double>&, double,
                                                std::span<Vec3<double>>);

template <class Real>
void gravity_term(const TermCall<Real>& c) {
  ScopedTimer t(c.times, Phase::gravity);
  accumulate_gravity_forces<Real>(c.body, c.gravity, c.weight, c.f);
}

template void gravity_term<float>(const TermCall<float>&);
template void gravity_term<double>(const TermCall<double>&);

}  // namespace softlab::solver
