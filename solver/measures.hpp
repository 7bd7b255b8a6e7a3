// Per-frame measures a reader of the seed's figures wants as numbers (issue: the seed's
// experiments): surface roughness, points inside collider walls, points that leaked through.
#pragma once

#include "solver/collision.hpp"
#include "solver/soft_body.hpp"

namespace softlab {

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

// Points inside the solid of any mesh collider (exact signed distance below −skin, whatever
// the collider's mode): points that ended inside a wall.
template <class Real>
[[nodiscard]] std::size_t points_inside_walls(const SoftBody<Real>& body,
                                              std::span<const Collider<Real>> colliders);

// Points with a mesh collider's surface crossed two or more times (an even number) above them:
// points that passed through a wall into a region the mesh covers (under a glass's bottom,
// outside its cup wall). Points in the open or in the cup see no surface above.
template <class Real>
[[nodiscard]] std::size_t points_leaked(const SoftBody<Real>& body, std::span<const Collider<Real>> colliders);

}  // namespace softlab
