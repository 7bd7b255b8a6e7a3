// Body control: the mass-spring force with damping, eqs. 3.49–3.51.
//
//   F_b,i = F_s,i + F_d,i                                               (3.49)
//   F_s,i = Σ_j k_s (|p_j − p_i| − l0_ij) (p_j − p_i) / |p_j − p_i|       (3.50)
//   F_d,i = Σ_j k_d ((v_j − v_i)·d̂) d̂            axial form, eq. 2.4 (default)
//   F_d,i = Σ_j k_d h (v_j − v_i)                  isotropic form, eq. 3.51
//
// The seed prints 3.51 as k_d h (v_i − v_j), which would push velocities apart; we use the sign
// that opposes the relative velocity, and keep its factor h (the time step) as printed.
// Each spring's force is evaluated once per endpoint from the same ordered pair (lower index
// first) and negated for the upper one, so the two ends get exactly opposite forces.
#pragma once

#include "solver/soft_body.hpp"

namespace softlab {

// f[i] += weight · F_b,i for every point (a gather over each point's springs).
template <class Real>
void accumulate_spring_forces(const SoftBody<Real>& body, std::span<const Vec3<Real>> x,
                              std::span<const Vec3<Real>> v, Real weight, Real dt,
                              std::span<Vec3<Real>> f);

// Σ_e ½ k_s (l − l0)² — the potential energy of the springs (unweighted).
template <class Real>
[[nodiscard]] double spring_energy(const SoftBody<Real>& body, std::span<const Vec3<Real>> x);

}  // namespace softlab
