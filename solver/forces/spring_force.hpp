// SPDX-License-Identifier: MIT
// Body control: the mass-spring force with damping, eqs. 3.49–3.51.
//
//   F_b,i = F_s,i + F_d,i                                               (3.49)
//   F_s,i = Σ_j k_s (|p_j − p_i| − l0_ij) (p_j − p_i) / |p_j − p_i|       (3.50)
//   F_d,i = Σ_j k_d ((v_j − v_i)·d̂) d̂            axial form, eq. 2.4 (default)
//   F_d,i = Σ_j k_d dt (v_j − v_i)                 isotropic form, eq. 3.51
//
// dt is the time step (the seed writes it h, which here names only the SPH radius). The seed
// prints 3.51 as k_d h (v_i − v_j), which would push velocities apart; we use the sign that
// opposes the relative velocity, and keep its factor, the time step, as printed.
//
// Each spring is evaluated once, on its first end (edge e = (a, b): d = p_b − p_a), into a
// per-spring buffer; then each point gathers its springs' forces in its incidence order, adding
// the force where it is the first end and subtracting it where it is the second. The two ends
// get exactly opposite forces, no two threads write one point, and the sum at each point has
// the same terms in the same order as the per-endpoint evaluation it replaces.
#pragma once

#include "solver/forces/term_call.hpp"
#include "solver/model/soft_body.hpp"

#include <optional>
#include <span>

namespace softlab::inline solver {

// f[i] += weight · F_b,i for every point.
template <class Real>
void accumulate_spring_forces(const SoftBody<Real>& body, std::span<const Vec3<Real>> x, std::span<const Vec3<Real>> v,
                              Real weight, Real dt, std::span<Vec3<Real>> f);

// f[i] = weight · F_b,i (+ plus): the same, overwriting f (the first term of eq. 3.1, so the force
// array needs no separate zeroing pass), then adding plus to every point when given (a caller's
// last, constant term, so it needs no pass of its own). Bitwise equal to zeroing f, accumulating,
// then adding plus in a second pass.
template <class Real>
void set_spring_forces(const SoftBody<Real>& body, std::span<const Vec3<Real>> x, std::span<const Vec3<Real>> v,
                       Real weight, Real dt, std::span<Vec3<Real>> f,
                       const std::optional<Vec3<Real>>& plus = std::nullopt);

// Σ_e ½ k_s (l − l0)² — the potential energy of the springs (unweighted).
template <class Real>
[[nodiscard]] double spring_energy(const SoftBody<Real>& body, std::span<const Vec3<Real>> x);

// The body term of eq. 3.1 (solver/forces/force_terms.hpp): f = α F_b (+ plus), the spring phase.
template <class Real>
void spring_term(const TermCall<Real>& c);

}  // namespace softlab::solver
