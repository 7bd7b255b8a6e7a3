// SPDX-License-Identifier: MIT
// The fluid strength S: how hard the SPH pressure (eqs. 3.52–3.54) resists a small deformation
// of a body at rest, against how hard its springs (3.50) resist the same deformation. It is
// dimensionless, depends on the mesh, h and the masses but not on the units, and lets a scene say
// "fluid as strong as the springs" (S = 1) instead of a raw gas constant k whose effect changes
// with every one of those.
//
// The deformation: a uniform compression about the centroid c, δx_i = −ε (p_i − c), from the
// rest shape (velocities zero, per-point rest densities ρ0_i = ρ_i, so no pressure at rest). Each
// term's restoring work is W = −Σ_i δF_i · δx_i, with δF_i its first-order force change; S is the
// ratio of the two works per unit weight (α and β left out: the terms of eq. 3.1 at weights α and
// β stand in the ratio β S / α).
//
// Springs. Every length shrinks by δl_e = −ε l0_e, each end feels k_s δl_e along the spring, so
//   W_s = ε² k_s Σ_e l0_e².
// SPH, symmetric form. At rest L_i = 0, so only δL_i = k δρ_i changes the force F_i = m f_i / ρ_i:
//   δρ_i = Σ_j m W'_poly6(r_ij) δr_ij,  δr_ij = −ε r_ij  ⇒  δρ_i = ε D_i,
//   D_i  = Σ_j m · 6 poly6 r_ij² (h² − r_ij²)²,
//   δF_i = −(m/ρ_i) Σ_j m (δL_i + δL_j)/(2 ρ_j) ∇W_spiky(r_i − r_j),
// and pairing the terms ij and ji (∇W is odd, δx_i − δx_j = −ε r_ij, ∇W_spiky(r)·r =
// −(45/π h⁶)(h − r)² r):
//   W_f = ε² k Σ_i Σ_{j ∈ N(i)} m² (D_i + D_j)/(4 ρ_i ρ_j) · (45/π h⁶)(h − r_ij)² r_ij.
// So S = k G / (k_s Σ_e l0_e²) with G the double sum above: linear in k, computed once from the
// rest shape. The seed's printed difference form (L_i − L_j) does not resist a uniform
// compression of an evenly sampled body at all (δL_i ≈ δL_j); the same k is used for both forms, so
// the map compares them at one gas constant.
#pragma once

#include "solver/model/soft_body.hpp"

namespace softlab::inline solver {

// S / k from the rest shape body.x0() and body.neighbors, which must be the rest shape's neighbour
// lists (make_soft_body calls this before the first step, when β > 0, and keeps the result in
// body.fluid_strength()). Infinite when the body has no springs or k_s = 0.
template <class Real>
[[nodiscard]] double fluid_strength_per_k(const SoftBody<Real>& body);

// The gas constant that gives strength S: S / fluid_strength_per_k. Throws InputError naming the
// body when no finite k can (k_s = 0, or no two points within h).
template <class Real>
[[nodiscard]] double gas_constant_for_strength(const SoftBody<Real>& body, double strength);

}  // namespace softlab::solver
