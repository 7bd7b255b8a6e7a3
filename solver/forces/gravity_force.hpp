// Gravity, eq. 3.58: F_g,i = m_i g.
#pragma once

#include "solver/model/soft_body.hpp"

namespace softlab {

// weight · m_i g: the same for every point (SoftBody has one point mass).
template <class Real>
[[nodiscard]] Vec3<Real> gravity_force(const SoftBody<Real>& body, const Vec3<Real>& g, Real weight) {
  return weight * (body.point_mass * g);  // 3.58, weighted by δ (3.1)
}

// f[i] += weight · m_i g.
template <class Real>
void accumulate_gravity_forces(const SoftBody<Real>& body, const Vec3<Real>& g, Real weight,
                               std::span<Vec3<Real>> f);

}  // namespace softlab
