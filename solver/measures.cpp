#include "solver/measures.hpp"

#include "solver/parallel.hpp"

#include <cmath>

namespace softlab {

template <class Real>
double surface_roughness(const SoftBody<Real>& body) {
  const std::size_t n = body.size();
  if (n == 0 || body.topology().edges.empty()) return 0;
  const auto umbrella = [&](std::size_t i) {
    Vec3d mean = Vec3d::Zero();
    const auto edges = body.topology().point_edges.row(i);
    if (edges.empty()) return 0.0;
    for (Index e : edges) {
      const auto [a, b] = body.topology().edges[e];
      mean += body.x[a == i ? b : a].template cast<double>();
    }
    mean /= static_cast<double>(edges.size());
    return (body.x[i].template cast<double>() - mean).norm();
  };
  const double sum = deterministic_sum(n, 0.0, umbrella);
  const double sum2 = deterministic_sum(n, 0.0, [&](std::size_t i) {
    const double u = umbrella(i);
    return u * u;
  });
  const double edge_sum = deterministic_sum(body.topology().edges.size(), 0.0, [&](std::size_t e) {
    const auto [a, b] = body.topology().edges[e];
    return static_cast<double>((body.x[b] - body.x[a]).norm());
  });
  const double mean = sum / double(n);
  const double spread = std::sqrt(std::max(0.0, sum2 / double(n) - mean * mean));
  const double edge = edge_sum / double(body.topology().edges.size());
  return edge > 0 ? spread / edge : 0.0;
}

template <class Real>
double shape_change(const SoftBody<Real>& body) {
  const std::size_t n = body.size();
  if (n == 0 || body.x0.size() != n) return 0;
  const Vec3d c = deterministic_sum(n, Vec3d(Vec3d::Zero()), [&](std::size_t i) { return Vec3d(body.x[i].template cast<double>()); }) / double(n);
  const Vec3d c0 = deterministic_sum(n, Vec3d(Vec3d::Zero()), [&](std::size_t i) { return Vec3d(body.x0[i].template cast<double>()); }) / double(n);
  const double moved = deterministic_sum(n, 0.0, [&](std::size_t i) {
    return (body.x[i].template cast<double>() - c - (body.x0[i].template cast<double>() - c0)).squaredNorm();
  });
  const double size = deterministic_sum(n, 0.0, [&](std::size_t i) { return (body.x0[i].template cast<double>() - c0).squaredNorm(); });
  return size > 0 ? std::sqrt(moved / size) : 0.0;
}

template <class Real>
std::size_t points_inside_walls(const SoftBody<Real>& body, std::span<const Collider<Real>> colliders) {
  std::size_t total = 0;
  for (const Collider<Real>& c : colliders)
    if (c.shape)
      total += deterministic_sum(body.size(), std::size_t(0), [&](std::size_t i) -> std::size_t {
        return c.shape->surface_distance(body.x[i]) < -c.shape->skin() ? 1 : 0;
      });
  return total;
}

template <class Real>
std::size_t points_leaked(const SoftBody<Real>& body, std::span<const Collider<Real>> colliders) {
  std::size_t total = 0;
  for (const Collider<Real>& c : colliders)
    if (c.shape)
      total += deterministic_sum(body.size(), std::size_t(0), [&](std::size_t i) -> std::size_t {
        const int k = c.shape->crossings_above(body.x[i]);
        return k >= 2 && k % 2 == 0 ? 1 : 0;
      });
  return total;
}

#define SOFTLAB_INSTANTIATE(Real)                                                                    \
  template double surface_roughness<Real>(const SoftBody<Real>&);                                    \
  template double shape_change<Real>(const SoftBody<Real>&);                                         \
  template std::size_t points_inside_walls<Real>(const SoftBody<Real>&, std::span<const Collider<Real>>); \
  template std::size_t points_leaked<Real>(const SoftBody<Real>&, std::span<const Collider<Real>>);
SOFTLAB_INSTANTIATE(float)
SOFTLAB_INSTANTIATE(double)
#undef SOFTLAB_INSTANTIATE

}  // namespace softlab
