// SPDX-License-Identifier: MIT
// The implicit Euler step of a spring system, solved by Newton's method on dense matrices: the
// reference the position-based and local/global schemes converge to. With the other forces F
// explicit (taken at the start of the step) and damping c on each spring's relative velocity,
// the step's end positions x solve
//   g(x) = M (x − y) + h² ∇E(x) + h c L (x − x_n) = 0,   y = x_n + h v_n + h² M⁻¹ F,
// E = Σ_e ½ k (|x_b − x_a| − l0_e)², L the springs' graph Laplacian.
#pragma once

#include "solver/model/soft_body.hpp"

#include <Eigen/Dense>

#include <vector>

namespace softlab::test {

struct SpringSystem {
  std::vector<Vec3d> x, v, force;  // state at the start of the step, the other forces
  std::vector<Edge> springs;
  std::vector<double> rest;
  double k = 0, c = 0, mass = 0, h = 0;  // per spring; per point
};

// The end positions of the step, to Newton's convergence (‖g‖ below 1e-13 of its start).
inline std::vector<Vec3d> implicit_euler_positions(const SpringSystem& s) {
  const auto n = static_cast<Eigen::Index>(s.x.size());
  Eigen::VectorXd xn(3 * n), y(3 * n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto p = static_cast<std::size_t>(i);
    xn.segment<3>(3 * i) = s.x[p];
    y.segment<3>(3 * i) = s.x[p] + s.h * s.v[p] + s.h * s.h / s.mass * s.force[p];
  }
  Eigen::VectorXd x = y;
  double first = -1;
  for (int it = 0; it < 50; ++it) {
    Eigen::VectorXd g = s.mass * (x - y);
    Eigen::MatrixXd hess = s.mass * Eigen::MatrixXd::Identity(3 * n, 3 * n);
    for (std::size_t e = 0; e < s.springs.size(); ++e) {
      const Eigen::Index a = s.springs[e][0], b = s.springs[e][1];
      const Vec3d d = x.segment<3>(3 * b) - x.segment<3>(3 * a);
      const double len = d.norm();
      const Vec3d u = d / len;
      const Vec3d grad = s.k * (len - s.rest[e]) * u;  // ∂E/∂x_b
      const Vec3d damp =
          s.c * (x.segment<3>(3 * b) - xn.segment<3>(3 * b) - x.segment<3>(3 * a) + xn.segment<3>(3 * a));
      g.segment<3>(3 * b) += s.h * s.h * grad + s.h * damp;
      g.segment<3>(3 * a) -= s.h * s.h * grad + s.h * damp;
      const Eigen::Matrix3d uu = u * u.transpose();
      const Eigen::Matrix3d ke = s.h * s.h * s.k * (uu + (1 - s.rest[e] / len) * (Eigen::Matrix3d::Identity() - uu)) +
                                 s.h * s.c * Eigen::Matrix3d::Identity();
      hess.block<3, 3>(3 * a, 3 * a) += ke;
      hess.block<3, 3>(3 * b, 3 * b) += ke;
      hess.block<3, 3>(3 * a, 3 * b) -= ke;
      hess.block<3, 3>(3 * b, 3 * a) -= ke;
    }
    if (first < 0) first = g.norm();
    if (g.norm() <= 1e-13 * first) break;
    x -= hess.partialPivLu().solve(g);
  }
  std::vector<Vec3d> out(s.x.size());
  for (Eigen::Index i = 0; i < n; ++i) out[static_cast<std::size_t>(i)] = x.segment<3>(3 * i);
  return out;
}

inline double max_distance(const std::vector<Vec3d>& a, const std::vector<Vec3d>& b) {
  double d = 0;
  for (std::size_t i = 0; i < a.size(); ++i) d = std::max(d, (a[i] - b[i]).norm());
  return d;
}

}  // namespace softlab::test
