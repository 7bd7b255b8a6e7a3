// Gravity, eq. 3.58: F_g,i = m_i g.
#pragma once

#include "solver/soft_body.hpp"

namespace softlab {

// f[i] += weight · m_i g.
template <class Real>
void accumulate_gravity_forces(const SoftBody<Real>& body, const Vec3<Real>& g, Real weight,
                               std::span<Vec3<Real>> f);

}  // namespace softlab
