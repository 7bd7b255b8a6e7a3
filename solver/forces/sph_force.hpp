// SPDX-License-Identifier: MIT
// Fluidity control: SPH on the surface points, eqs. 3.52–3.56 with the kernels of Müller et al.
// 2003 (the seed's eqs. 2.21–2.27). h is the support radius h_w; neighbours have |r_ij| <= h.
//
//   ρ_i   = Σ_j m_j W_poly6(r_ij), j = i included                        (3.52)
//   L_i   = k (ρ_i − ρ0)                                                 (3.53)
//   F_p,i = −Σ_j m_j (L_i + L_j) / (2 ρ_j) ∇W_spiky(r_i − r_j)   symmetric form (default)
//   F_p,i = −Σ_j m_j (L_i − L_j) / (2 ρ_j) ∇W_spiky(r_i − r_j)   the seed's form as printed (3.54)
//   F_v,i = μ Σ_j m_j (v_j − v_i) / ρ_j ∇²W_visc(r_ij)                   (3.55)
//   F_f,i = F_p,i + F_v,i                                                (3.56)
//
// with the kernels W_poly6, ∇W_spiky and ∇²W_visc of solver/model/sph_kernels.hpp, computed
// once per body (BodySettings::sph).
//
// Including j = i in the density keeps an isolated point's ρ at m W(0) > 0, so no division by
// zero. The printed difference form gives no force between two isolated points (their densities
// are equal) and pushes towards higher pressure; docs/design.md explains why the symmetric form is
// the default.
//
// Force, not force density: in Müller et al. the sums above are force densities f_i, and a
// particle accelerates by a_i = f_i / ρ_i. We apply F_i = m_i f_i / ρ_i to surface point i (the
// seed adds the sums as forces, which for unequal densities breaks Newton's third law). With
// equal masses the pair terms are then exactly opposite in exact arithmetic,
//   F_ij = −m² (L_i + L_j) / (2 ρ_i ρ_j) ∇W(r_i − r_j) = −F_ji,
// so SPH conserves momentum like the springs and the pressure do.
#pragma once

#include "solver/forces/term_call.hpp"
#include "solver/model/soft_body.hpp"

namespace softlab::inline solver {

// Builds the body's neighbour search on x and fills body.neighbors. `checked`: x is a state the
// world has checked finite (the start of a step), so the search need not check it again.
template <class Real>
void find_sph_neighbors(SoftBody<Real>& body, std::span<const Vec3<Real>> x, bool checked = false);

// body.density (3.52) and body.pressure (3.53) from body.neighbors.
template <class Real>
void compute_sph_density(SoftBody<Real>& body, std::span<const Vec3<Real>> x);

// f[i] += weight · m_i/ρ_i · (F_p,i + F_v,i), from the density and pressure already computed.
template <class Real>
void accumulate_sph_forces(const SoftBody<Real>& body, std::span<const Vec3<Real>> x, std::span<const Vec3<Real>> v,
                           Real weight, std::span<Vec3<Real>> f);

// The fluid term of eq. 3.1 (solver/forces/force_terms.hpp): the neighbour search (its own
// phase), then the densities and f += β F_f (the SPH phase).
template <class Real>
void sph_term(const TermCall<Real>& c);

}  // namespace softlab::solver
