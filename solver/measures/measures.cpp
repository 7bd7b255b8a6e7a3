// SPDX-License-Identifier: MIT
#include "solver/measures/measures.hpp"

#include "solver/kernels/parallel.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace softlab::inline solver {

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
  if (n == 0 || body.x0().size() != n) return 0;
  const Vec3d c = deterministic_sum(n, Vec3d(Vec3d::Zero()),
                                    [&](std::size_t i) { return Vec3d(body.x[i].template cast<double>()); }) /
                  double(n);
  const Vec3d c0 = deterministic_sum(n, Vec3d(Vec3d::Zero()),
                                     [&](std::size_t i) { return Vec3d(body.x0()[i].template cast<double>()); }) /
                   double(n);
  const double moved = deterministic_sum(n, 0.0, [&](std::size_t i) {
    return (body.x[i].template cast<double>() - c - (body.x0()[i].template cast<double>() - c0)).squaredNorm();
  });
  const double size = deterministic_sum(
      n, 0.0, [&](std::size_t i) { return (body.x0()[i].template cast<double>() - c0).squaredNorm(); });
  return size > 0 ? std::sqrt(moved / size) : 0.0;
}

namespace {

using Harmonics = Eigen::Matrix<double, 9, 1>;

// The real spherical harmonics of degree ≤ 2 on the unit vector u, unnormalised (a least-squares
// fit does not need the normalisation).
Harmonics harmonics(const Vec3d& u) {
  Harmonics y;
  y << 1, u.x(), u.y(), u.z(), u.x() * u.y(), u.y() * u.z(), u.x() * u.z(), u.x() * u.x() - u.y() * u.y(),
      3 * u.z() * u.z() - 1;
  return y;
}

// Sums over the points a fixed block at a time: the same sums on any thread count, and no task
// per point (a small body is one block, done inline).
constexpr std::size_t kBlock = 4096;
template <class T, class Term>
T block_sum(std::size_t n, T zero, Term&& term) {
  if (n <= kBlock) {  // one block: no task at all (starting one costs more than the sum)
    T acc = zero;
    for (std::size_t i = 0; i < n; ++i) acc += term(i);
    return acc;
  }
  return deterministic_sum((n + kBlock - 1) / kBlock, zero, [&](std::size_t b) {
    T acc = zero;
    for (std::size_t i = b * kBlock; i < std::min(n, (b + 1) * kBlock); ++i) acc += term(i);
    return acc;
  });
}

template <class Real>
Vec3d point(const std::vector<Vec3<Real>>& x, std::size_t i) {
  return x[i].template cast<double>();
}

}  // namespace

template <class Real>
RestHarmonics rest_harmonics(const SoftBody<Real>& body) {
  RestHarmonics rest;
  const std::size_t n = body.x0().size();
  if (n < 10) return rest;
  rest.center = block_sum(n, Vec3d(Vec3d::Zero()), [&](std::size_t i) { return point(body.x0(), i); }) / double(n);
  rest.mean_radius =
      block_sum(n, 0.0, [&](std::size_t i) { return (point(body.x0(), i) - rest.center).norm(); }) / double(n);
  Eigen::Matrix<double, 9, 9> ata = Eigen::Matrix<double, 9, 9>::Zero();
  rest.rest_part = Harmonics::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3d d = point(body.x0(), i) - rest.center;
    const double r = d.norm();
    const Harmonics y = harmonics(r > 0 ? Vec3d(d / r) : Vec3d::UnitY());
    ata.noalias() += y * y.transpose();
    rest.rest_part += y * (r / rest.mean_radius);
  }
  const Eigen::LDLT<Eigen::Matrix<double, 9, 9>> normal(ata);
  if (!(rest.mean_radius > 0) || normal.info() != Eigen::Success || !normal.isPositive()) {
    rest.mean_radius = 0;
    return rest;
  }
  rest.normal_inverse = normal.solve(Eigen::Matrix<double, 9, 9>::Identity());
  return rest;
}

template <class Real>
Undulation undulation(const SoftBody<Real>& body, const RestHarmonics& rest) {
  const std::size_t n = body.size();
  if (rest.mean_radius == 0 || body.x0().size() != n) return {};
  const Vec3d c = block_sum(n, Vec3d(Vec3d::Zero()), [&](std::size_t i) { return point(body.x, i); }) / double(n);
  // δ_i = r_i / r̄ − r0_i / r̄0, so Σ y_i δ_i = (Σ y_i r_i) / r̄ − rest_part: one pass gives r̄ and the fit.
  struct Sums {
    double r = 0;
    Harmonics yr = Harmonics::Zero();
    Sums& operator+=(const Sums& o) {
      r += o.r, yr += o.yr;
      return *this;
    }
    Sums operator+(const Sums& o) const { return Sums(*this) += o; }
  };
  std::vector<double> delta(n);  // r_i, then δ_i, then its residual
  const Sums sums = block_sum(n, Sums{}, [&](std::size_t i) {
    const Vec3d d0 = point(body.x0(), i) - rest.center;
    const double r0 = d0.norm();
    delta[i] = (point(body.x, i) - c).norm();
    return Sums{delta[i], harmonics(r0 > 0 ? Vec3d(d0 / r0) : Vec3d::UnitY()) * delta[i]};
  });
  const double mean_r = sums.r / double(n);
  if (!(mean_r > 0)) return {};
  const Harmonics a = rest.normal_inverse * (sums.yr / mean_r - rest.rest_part);
  Undulation u;
  u.amplitude = std::sqrt(block_sum(n, 0.0,
                                    [&](std::size_t i) {
                                      const Vec3d d0 = point(body.x0(), i) - rest.center;
                                      const double r0 = d0.norm();
                                      const Harmonics y = harmonics(r0 > 0 ? Vec3d(d0 / r0) : Vec3d::UnitY());
                                      delta[i] = delta[i] / mean_r - r0 / rest.mean_radius - y.dot(a);
                                      return delta[i] * delta[i];
                                    }) /
                          double(n));
  double length = 0;
  std::size_t crossing = 0;
  for (const Edge& e : body.topology().edges) {
    length += (point(body.x, e[1]) - point(body.x, e[0])).norm();
    crossing += (delta[e[0]] < 0) != (delta[e[1]] < 0);
  }
  // Below a billionth of the radius the residual is rounding, and its zero crossings noise.
  if (u.amplitude < 1e-9) return {};
  if (crossing > 0) u.wavelength = 4 * length / (std::numbers::pi * double(crossing));
  return u;
}

template <class Real>
Undulation undulation(const SoftBody<Real>& body) {
  return undulation(body, rest_harmonics(body));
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

#define SOFTLAB_INSTANTIATE(Real)                                                                         \
  template double surface_roughness<Real>(const SoftBody<Real>&);                                         \
  template double shape_change<Real>(const SoftBody<Real>&);                                              \
  template RestHarmonics rest_harmonics<Real>(const SoftBody<Real>&);                                     \
  template Undulation undulation<Real>(const SoftBody<Real>&, const RestHarmonics&);                      \
  template Undulation undulation<Real>(const SoftBody<Real>&);                                            \
  template std::size_t points_inside_walls<Real>(const SoftBody<Real>&, std::span<const Collider<Real>>); \
  template std::size_t points_leaked<Real>(const SoftBody<Real>&, std::span<const Collider<Real>>);
SOFTLAB_INSTANTIATE(float)
SOFTLAB_INSTANTIATE(double)
#undef SOFTLAB_INSTANTIATE

}  // namespace softlab::solver
