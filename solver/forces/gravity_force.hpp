// SPDX-License-Identifier: MIT
// Gravity, eq. 3.58: F_g,i = m_i g.
#pragma once

#include "solver/forces/term_call.hpp"
#include "solver/model/soft_body.hpp"

namespace softlab::inline solver {

// weight · m_i g: the same for every point (SoftBody has one point mass).
template <class Real>
[[nodiscard]] Vec3<Real> gravity_force(const SoftBody<Real>& body, const Vec3<Real>& g, Real weight) {
  return weight * (body.point_mass() * g);  // 3.58, weighted by δ (3.1)
}

// f[i] += weight · m_i g.
template <class Real>
void accumulate_gravity_forces(const SoftBody<Real>& body, const Vec3<Real>& g, Real weight, std::span<Vec3<Real>> f);

// The gravity term of eq. 3.1 (solver/forces/force_terms.hpp): its pass of its own, f += δ m g
// (the gravity phase), and the constant δ m g that another pass adds instead.
template <class Real>
void gravity_term(const TermCall<Real>& c);
template <class Real>
[[nodiscard]] Vec3<Real> gravity_constant(const TermCall<Real>& c) {
  return gravity_force(c.body, c.gravity, c.weight);
}

}  // namespace softlab::solver
