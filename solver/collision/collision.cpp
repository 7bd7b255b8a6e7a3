// SPDX-License-Identifier: MIT
#include "solver/collision/collision.hpp"

#include "solver/kernels/parallel.hpp"
#include "solver/kernels/scans.hpp"
#include "solver/mesh/mesh_io.hpp"

#include <algorithm>
#include <atomic>
#include <numeric>

namespace softlab::inline solver {

template <class Real>
Collider<Real>::Collider(const ColliderSpec& s)
    : kind(s.kind),
      point(s.point.cast<Real>()),
      normal(s.normal.normalized().cast<Real>()),
      center(s.center.cast<Real>()),
      radius(static_cast<Real>(s.radius)),
      radii((s.radii.minCoeff() > 0 ? s.radii : Vec3d::Constant(s.radius)).cast<Real>()),
      inside(s.inside),
      restitution(static_cast<Real>(s.restitution)),
      friction(static_cast<Real>(s.friction)) {
  if (s.kind != ColliderSpec::Kind::mesh) return;
  Mesh m = read_mesh(s.file);
  remove_unreferenced_points(m);
  scale(m, s.scale);
  translate(m, s.translate);
  for (const Vec3d& p : m.points)
    if (!(p.cwiseAbs().maxCoeff() <= 1e6))
      throw InputError("collider '" + s.name + "' (" + s.file.string() +
                       "): a point lies outside the +-1e6 m a scene "
                       "may span after scale and translate");
  try {
    shape = std::make_shared<const MeshShape<Real>>(m, s.mode, s.threshold, s.depth);
  } catch (const InputError& e) {
    throw InputError("collider '" + s.name + "' (" + s.file.string() + "): " + e.what());
  }
}

namespace {

// A plane's signed distance n · (x − p), summed as (x + y) + z: the one expression of
// Collider::distance, respond() and the sweep before it.
template <class Real>
[[gnu::always_inline]] inline Real plane_distance(const Vec3<Real>& n, const Vec3<Real>& p, const Real* x) {
  return (n.x() * (x[0] - p.x()) + n.y() * (x[1] - p.y())) + n.z() * (x[2] - p.z());
}

template <class Real>
Real plane_distance(const Collider<Real>& c, const Vec3<Real>& x) {
  return plane_distance(c.normal, c.point, x.data());
}

}  // namespace

template <class Real>
Real Collider<Real>::distance(const Vec3<Real>& x, Vec3<Real>& n) const {
  if (kind == ColliderSpec::Kind::mesh) return shape->distance(x, n);
  return distance(x, n, {});
}

template <class Real>
Real Collider<Real>::distance(const Vec3<Real>& x, Vec3<Real>& n, std::span<const Index> near) const {
  if (kind == ColliderSpec::Kind::plane) {
    n = normal;
    return plane_distance(*this, x);
  }
  if (kind == ColliderSpec::Kind::mesh) return shape->distance(x, n, near);
  const Vec3<Real> d = x - center;
  const Real len = d.norm();
  n = len > Real(0) ? Vec3<Real>(d / len) : Vec3<Real>::UnitY();
  // |q| = 1 on the surface; the surface point on the ray through x is centre + d / |q|.
  const Real q = d.cwiseQuotient(radii).norm();
  const Real outside = q > Real(0) ? len * (Real(1) - Real(1) / q) : -radii.minCoeff();
  if (!inside) return outside;
  n = -n;
  return -outside;
}

namespace {

// Pushes point i out of collider c and changes its velocity (the response described in the header).
// Inlined into the per-point loop, with a plane's distance written out here: the floor is met by
// every point of every step, and a call per point cost as much as the test.
template <class Real>
[[gnu::always_inline]] inline bool respond(SoftBody<Real>& body, std::size_t i, const Collider<Real>& c,
                                           std::span<const Index> near) {
  Vec3<Real> n;
  Real s;
  if (c.kind == ColliderSpec::Kind::plane) {  // Collider::distance's plane case
    s = plane_distance(c, body.x[i]);
    if (!(s < Real(0))) return false;
    n = c.normal;
  } else {
    s = c.distance(body.x[i], n, near);
    if (!(s < Real(0))) return false;
  }
  body.x[i] -= s * n;  // back onto the surface
  Vec3<Real>& v = body.v[i];
  const Real vn = v.dot(n);
  if (vn < Real(0)) {
    const Vec3<Real> vt = v - vn * n;
    const Real vt_len = vt.norm();
    const Real dvn = (Real(1) + c.restitution) * -vn;
    const Real keep = vt_len > Real(0) ? std::max(Real(0), Real(1) - c.friction * dvn / vt_len) : Real(0);
    v = keep * vt - c.restitution * vn * n;
  }
  return true;
}

template <class Real>
bool needs_vertices(const Collider<Real>& c) {
  return c.kind == ColliderSpec::Kind::mesh && c.shape->mode() == MeshColliderMode::points;
}

}  // namespace

template <class Real>
std::size_t resolve_collisions(SoftBody<Real>& body, std::span<const Collider<Real>> colliders) {
  std::size_t total = 0;
  Csr near;  // a points-mode mesh collider's vertices near each point, found in one query
  // One parallel pass per run of colliders; a points-mode mesh collider starts a new run, as its
  // vertex query must see the points where the colliders before it left them.
  for (std::size_t first = 0; first < colliders.size();) {
    std::size_t last = first + 1;
    while (last < colliders.size() && !needs_vertices(colliders[last])) ++last;
    const bool vertices = needs_vertices(colliders[first]);
    if (vertices) colliders[first].shape->near_vertices(body.x, near);
    total += deterministic_block_sum(body.size(), std::size_t(0), [&](std::size_t begin, std::size_t end) {
      std::size_t contacts = 0;
      for (std::size_t i = begin; i < end; ++i)
        for (std::size_t k = first; k < last; ++k)
          contacts += respond(body, i, colliders[k], vertices && k == first ? near.row(i) : std::span<const Index>{});
      return contacts;
    });
    first = last;
  }
  return total;
}

template <class Real>
bool responds_per_point(std::span<const Collider<Real>> colliders) {
  return std::none_of(colliders.begin(), colliders.end(), needs_vertices<Real>);
}

namespace {

// Whether one of the n points at x (three coordinates each) is behind plane c, by the distance
// respond() computes; without a branch per point.
template <class Real>
bool any_behind(const Collider<Real>& c, const Real* x, std::size_t n) {
  const Vec3<Real> normal = c.normal, point = c.point;  // copies the compiler need not reload per point
  return count_where(n, [&](std::size_t i) { return plane_distance(normal, point, x + 3 * i) < Real(0); }) > 0;
}

// Whether no point in the box is behind plane c: the box's corner farthest along −normal, whose
// distance bounds each point's from below (PointBox), is not behind it.
template <class Real>
bool box_in_front(const Collider<Real>& c, const PointBox<Real>& box) {
  Real corner[3];
  for (int k = 0; k < 3; ++k) corner[k] = c.normal[k] >= Real(0) ? box.lo[k] : box.hi[k];
  return !(plane_distance(c.normal, c.point, corner) < Real(0));
}

}  // namespace

template <class Real>
std::size_t resolve_collisions(SoftBody<Real>& body, std::span<const Collider<Real>> colliders, std::size_t begin,
                               std::size_t end, const PointBox<Real>* box) {
  // In most steps most points touch nothing. Points that are all in front of every collider, each
  // a plane, meet none of them (the tests move nothing, so a later plane sees what an earlier one
  // left); other points go one by one. For each plane the box decides at once; without one, or
  // where it reaches behind the plane, a sweep over the points does.
  const bool bounded = box && box->finite;
  if (std::all_of(colliders.begin(), colliders.end(), [&](const Collider<Real>& c) {
        return c.kind == ColliderSpec::Kind::plane &&
               ((bounded && box_in_front(c, *box)) ||
                !any_behind(c, scalars(std::span<const Vec3<Real>>(body.x)) + 3 * begin, end - begin));
      }))
    return 0;
  std::size_t contacts = 0;
  for (std::size_t i = begin; i < end; ++i)
    for (const Collider<Real>& c : colliders) contacts += respond(body, i, c, {});
  return contacts;
}

template <class Real>
std::size_t resolve_collisions(std::vector<SoftBody<Real>>& bodies, std::span<const Collider<Real>> colliders) {
  if (colliders.empty()) return 0;
  std::vector<std::size_t> contacts(bodies.size(), 0);
  const auto one = [&](std::size_t b) { contacts[b] = resolve_collisions<Real>(bodies[b], colliders); };
  if (bodies.size() == 1 || !responds_per_point(colliders))
    for (std::size_t b = 0; b < bodies.size(); ++b) one(b);
  else
    parallel_for_bodies(bodies.size(), one);
  return std::accumulate(contacts.begin(), contacts.end(), std::size_t(0));
}

template struct Collider<float>;
template struct Collider<double>;
template std::size_t resolve_collisions<float>(SoftBody<float>&, std::span<const Collider<float>>);
template std::size_t resolve_collisions<double>(SoftBody<double>&, std::span<const Collider<double>>);
template bool responds_per_point<float>(std::span<const Collider<float>>);
template bool responds_per_point<double>(std::span<const Collider<double>>);
template std::size_t resolve_collisions<float>(SoftBody<float>&, std::span<const Collider<float>>, std::size_t,
                                               std::size_t, const PointBox<float>*);
template std::size_t resolve_collisions<double>(SoftBody<double>&, std::span<const Collider<double>>, std::size_t,
                                                std::size_t, const PointBox<double>*);
template std::size_t resolve_collisions<float>(std::vector<SoftBody<float>>&, std::span<const Collider<float>>);
template std::size_t resolve_collisions<double>(std::vector<SoftBody<double>>&, std::span<const Collider<double>>);

}  // namespace softlab::solver
