// SPDX-License-Identifier: MIT
// `drag`: a force term of the example's own, linear air drag on every point, f_i += −ε c v_i with
// c = 0.05 N s/m, in eq. 3.1 beside softlab's terms when a body says `added_term = "drag"`
// (its weight ε is the body's `weights.epsilon`).
#pragma once

#include <solver/forces/term_call.hpp>

template <class Real>
void linear_drag(const softlab::TermCall<Real>& c) {
  const Real k = c.weight * Real(0.05);
  for (std::size_t i = 0; i < c.f.size(); ++i) c.f[i] -= k * c.v[i];
}
