// SPDX-License-Identifier: MIT
// Per-frame measures a reader of the seed's figures wants as numbers (issue: the seed's
// experiments): surface roughness, points inside collider walls, points that leaked through.
#pragma once

#include "solver/collision/collision.hpp"
#include "solver/model/soft_body.hpp"

#include <Eigen/Dense>

namespace softlab::inline solver {

// Surface roughness: for each point, u_i = |x_i − mean of its spring neighbours| (the length
// of the umbrella operator, a discrete mean-curvature normal); the roughness is the standard
// deviation of u_i over the body divided by the body's mean spring length. A smooth sphere
// has nearly equal u_i everywhere and a small value; ripples spread them. Scale-free.
template <class Real>
[[nodiscard]] double surface_roughness(const SoftBody<Real>& body);

// Shape change: the RMS distance of the points from their rest positions once both are
// centred on their centroids, divided by the rest shape's RMS radius about its centroid.
// 0 for a body that only moved; it grows as the body bloats, sags or crumples (the face's
// "outline kept" of Table 5-2).
template <class Real>
[[nodiscard]] double shape_change(const SoftBody<Real>& body);

// Undulation: surface waves, told apart from a collapse. Each point's radial distance from the
// centroid over the mean, against the same at rest, δ_i = r_i / r̄ − r0_i / r̄0, is a function on
// the rest shape's directions u0_i (the body's own parameterisation: it needs no re-sorting as
// the body turns or deforms). Its least-squares fit by the real spherical harmonics of degree
// ≤ 2 (the constant; ℓ = 1, a shift; ℓ = 2, a squash or stretch into an ellipsoid: the slow
// shapes of a fall, a bounce or a collapse) is removed; `amplitude` is the RMS of the rest, a
// fraction of the mean radius. `wavelength` (m) is the mean spacing of that residual's waves
// from its zero crossings (Buffon): the zero lines of a wave of length λ are λ/2 apart, and a
// segment of length l at a random angle crosses such a family with probability 4l / (πλ), so
// λ = 4 Σ l_e / (π N) over the springs, N of which join points of opposite sign. A crumpled
// surface has a wavelength of a few springs; the seed's "undulating surface waves" longer ones.
// Both 0 for a body of fewer than 10 points or a residual under 1e-9 (rounding); the
// wavelength 0 with no crossing. The fit's matrix depends on
// the rest shape only, so it is factored once per body (RestHarmonics, which World keeps).
struct Undulation {
  double amplitude = 0, wavelength = 0;
};
struct RestHarmonics {
  Vec3d center = Vec3d::Zero();
  double mean_radius = 0;  // 0: no fit (too few points, or a degenerate rest shape)
  // (Σ y(u0_i) y(u0_i)ᵀ)⁻¹, from its LDLT factor (a plain matrix: an uncomputed LDLT is not
  // safe to copy)
  Eigen::Matrix<double, 9, 9> normal_inverse = Eigen::Matrix<double, 9, 9>::Zero();
  Eigen::Matrix<double, 9, 1> rest_part = Eigen::Matrix<double, 9, 1>::Zero();  // Σ y(u0_i) r0_i / r̄0
};
template <class Real>
[[nodiscard]] RestHarmonics rest_harmonics(const SoftBody<Real>& body);
template <class Real>
[[nodiscard]] Undulation undulation(const SoftBody<Real>& body, const RestHarmonics& rest);
// The same, factoring the rest fit on the way (tests, tools).
template <class Real>
[[nodiscard]] Undulation undulation(const SoftBody<Real>& body);

// Points inside the solid of any mesh collider (exact signed distance below −skin, whatever
// the collider's mode): points that ended inside a wall.
template <class Real>
[[nodiscard]] std::size_t points_inside_walls(const SoftBody<Real>& body, std::span<const Collider<Real>> colliders);

// Points with a mesh collider's surface crossed two or more times (an even number) above them:
// points that passed through a wall into a region the mesh covers (under a glass's bottom,
// outside its cup wall). Points in the open or in the cup see no surface above.
template <class Real>
[[nodiscard]] std::size_t points_leaked(const SoftBody<Real>& body, std::span<const Collider<Real>> colliders);

}  // namespace softlab::solver
