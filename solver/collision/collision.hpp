// SPDX-License-Identifier: MIT
// Rigid colliders and the collision response (seed 4.3–4.4 leaves the response open; docs/design.md
// "Collision"). A point found inside a collider is moved back to its surface, its approaching
// normal velocity is reversed and scaled by the restitution e, and its tangential velocity loses
// at most μ times the normal velocity change (Coulomb friction):
//   v_n' = −e v_n,   v_t' = v_t · max(0, 1 − μ (1 + e) |v_n| / |v_t|).
// An ellipsoid (a sphere with unequal semi-axes) projects a point radially, from its centre,
// onto the surface; `inside` keeps bodies within it (a rib cage) instead of outside.
#pragma once

#include "solver/collision/mesh_collider.hpp"
#include "solver/kernels/scans.hpp"
#include "solver/model/soft_body.hpp"
#include "solver/scene/scene.hpp"

#include <memory>

namespace softlab::inline solver {

template <class Real>
struct Collider {
  ColliderSpec::Kind kind;
  Vec3<Real> point, normal;  // plane
  Vec3<Real> center;         // sphere
  Real radius;
  Vec3<Real> radii;     // sphere: ellipsoid semi-axes
  bool inside = false;  // sphere: keep bodies inside
  Real restitution, friction;
  std::shared_ptr<const MeshShape<Real>> shape;  // mesh

  // Loads and places a mesh collider's file (throws InputError naming it).
  explicit Collider(const ColliderSpec& s);
  // Signed distance to the surface (negative inside) and the outward normal at the closest point.
  // `near`: a points-mode mesh collider's vertices near x (MeshShape::near_vertices).
  [[nodiscard]] Real distance(const Vec3<Real>& x, Vec3<Real>& normal_out, std::span<const Index> near) const;
  [[nodiscard]] Real distance(const Vec3<Real>& x, Vec3<Real>& normal_out) const;
};

// Resolves every point of the body against every collider, one collider after the other (each
// point meets them in the scene's order; independent per point, parallel). Returns the number
// of contacts (a point touching two colliders counts twice).
template <class Real>
std::size_t resolve_collisions(SoftBody<Real>& body, std::span<const Collider<Real>> colliders);

// Whether every collider responds to each point on its own, none being a points-mode mesh (whose
// vertex query sees all the points at once): then the points may meet them block by block, in
// the integration's pass over the points (World::step).
template <class Real>
[[nodiscard]] bool responds_per_point(std::span<const Collider<Real>> colliders);

// The points [begin, end) against every collider, each meeting them in the scene's order, as
// resolve_collisions does; requires responds_per_point. box, when given, bounds those points
// (solver/kernels/scans.hpp): a box in front of every collider, each a plane, meets none. Returns the
// number of contacts.
template <class Real>
std::size_t resolve_collisions(SoftBody<Real>& body, std::span<const Collider<Real>> colliders, std::size_t begin,
                               std::size_t end, const PointBox<Real>* box = nullptr);

// The same for every body, bodies side by side (2,048 space blobs have 162 points each, too few
// to split). Body by body when a collider is a points-mode mesh, whose vertex query runs one at
// a time. The points meet the same colliders in the same order either way.
template <class Real>
std::size_t resolve_collisions(std::vector<SoftBody<Real>>& bodies, std::span<const Collider<Real>> colliders);

}  // namespace softlab::solver
