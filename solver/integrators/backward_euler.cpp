// SPDX-License-Identifier: MIT
#include "solver/integrators/backward_euler.hpp"

#include "solver/integrators/conjugate_gradient.hpp"
#include "solver/kernels/parallel.hpp"

#include <algorithm>

namespace softlab::inline solver {

template <class Real>
void BackwardEulerSystem<Real>::build_pattern(std::size_t points, const std::vector<Edge>& edges) {
  // Block structure: every point with itself and with each spring's other end.
  std::vector<std::vector<Index>> blocks(points);  // per block column: block rows, sorted
  for (std::size_t i = 0; i < points; ++i) blocks[i].push_back(static_cast<Index>(i));
  for (const auto& [a, b] : edges) {
    blocks[a].push_back(b);
    blocks[b].push_back(a);
  }
  std::vector<Eigen::Triplet<Real>> entries;
  for (std::size_t c = 0; c < points; ++c) {
    std::sort(blocks[c].begin(), blocks[c].end());
    blocks[c].erase(std::unique(blocks[c].begin(), blocks[c].end()), blocks[c].end());
    for (Index r : blocks[c])
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) entries.emplace_back(int(3 * r + i), int(3 * c + j), Real(0));
  }
  const auto dim = static_cast<Eigen::Index>(3 * points);
  a_ = Eigen::SparseMatrix<Real>(dim, dim);
  a_.setFromTriplets(entries.begin(), entries.end());
  a_.makeCompressed();
  const auto block_at = [&](Index r, Index c) {
    BlockAt at;
    for (int j = 0; j < 3; ++j) {
      const Eigen::Index col = 3 * Eigen::Index(c) + j;
      const int* first = a_.innerIndexPtr() + a_.outerIndexPtr()[col];
      const int* last = a_.innerIndexPtr() + a_.outerIndexPtr()[col + 1];
      at[static_cast<std::size_t>(j)] = std::lower_bound(first, last, int(3 * r)) - a_.innerIndexPtr();
    }
    return at;
  };
  diagonal_.resize(points);
  for (std::size_t i = 0; i < points; ++i) diagonal_[i] = block_at(Index(i), Index(i));
  off_.resize(edges.size());
  for (std::size_t e = 0; e < edges.size(); ++e)
    off_[e] = {block_at(edges[e][0], edges[e][1]), block_at(edges[e][1], edges[e][0])};
  edges_ = edges;
  points_ = points;
  ++pattern_builds_;
}

template <class Real>
typename BackwardEulerSystem<Real>::Vector BackwardEulerSystem<Real>::assemble(const SoftBody<Real>& body, Real dt) {
  using Matrix3 = Eigen::Matrix<Real, 3, 3>;
  const std::size_t n = body.size();
  const std::vector<Edge>& edges = body.topology().edges;
  if (n != points_ || edges != edges_) build_pattern(n, edges);

  const Real alpha = static_cast<Real>(body.spec().weights.alpha);
  const Real ks = alpha * static_cast<Real>(body.spec().ks);
  const Real kd = alpha * static_cast<Real>(body.spec().kd);
  const bool axial = body.spec().damping == DampingForm::axial;

  Real* values = a_.valuePtr();
  std::fill(values, values + a_.nonZeros(), Real(0));
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t c = 0; c < 3; ++c) values[diagonal_[i][c] + Eigen::Index(c)] += body.point_mass();
  const auto add = [values](const BlockAt& at, const Matrix3& m) {
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i) values[at[static_cast<std::size_t>(j)] + i] += m(i, j);
  };
  Vector kv = Vector::Zero(Eigen::Index(3 * n));  // ∂F/∂x v, spring by spring
  for (std::size_t e = 0; e < edges.size(); ++e) {
    const auto [a, b] = edges[e];
    const Vec3<Real> d = body.x[b] - body.x[a];
    const Real len = d.norm();
    Matrix3 ke = Matrix3::Zero(), de = Matrix3::Zero();
    if (len > Real(0)) {
      const Vec3<Real> u = d / len;
      const Matrix3 uu = u * u.transpose();
      const Real transverse = std::max(Real(0), Real(1) - body.rest_length()[e] / len);
      ke = ks * (uu + transverse * (Matrix3::Identity() - uu));
      if (axial) de = kd * uu;
    }
    if (!axial) de = kd * dt * Matrix3::Identity();
    // ∂F_a/∂x_b = K_e, ∂F_a/∂x_a = −K_e (and the same for b); likewise for damping.
    const Matrix3 s = dt * de + dt * dt * ke;  // block of −(dt D + dt² K) on the diagonal
    add(diagonal_[a], s);
    add(diagonal_[b], s);
    add(off_[e][0], -s);
    add(off_[e][1], -s);
    // K_e (v_b − v_a) written out: Eigen's 3×3 product uses fused multiply-adds where the ISA
    // has them (its packet code ignores -ffp-contract=off), which changed the bits by machine.
    const Vec3<Real> dv = body.v[b] - body.v[a];
    Vec3<Real> kdv;
    for (int i = 0; i < 3; ++i) kdv[i] = ke(i, 0) * dv[0] + ke(i, 1) * dv[1] + ke(i, 2) * dv[2];
    kv.template segment<3>(Eigen::Index(3 * a)) += kdv;
    kv.template segment<3>(Eigen::Index(3 * b)) -= kdv;
  }
  const Eigen::Map<const Vector> f(body.f[0].data(), Eigen::Index(3 * n));
  return dt * (f + dt * kv);
}

template <class Real>
void BackwardEuler<Real>::advance(SoftBody<Real>& body, Real dt, const ForceEval<Real>& eval) {
  using Vector = typename BackwardEulerSystem<Real>::Vector;
  eval(body.x, body.v, body.f);
  const Vector rhs = system_.assemble(body, dt);
  Vector& dv = dv_;  // holds the last step's Δv: the warm start
  const CgReport cg = conjugate_gradient(system_.matrix(), rhs, dv,
                                         CgOptions{settings_.cg_tolerance, settings_.cg_max_iterations,
                                                   settings_.cg_preconditioner, settings_.cg_warm_start});
  iterations_ = cg.iterations;
  error_ = cg.error;

  parallel_for_points(body.size(), [&](std::size_t i) {
    body.v[i] += dv.template segment<3>(Eigen::Index(3 * i));
    body.x[i] += dt * body.v[i];
  });
}

template class BackwardEulerSystem<float>;
template class BackwardEulerSystem<double>;
template class BackwardEuler<float>;
template class BackwardEuler<double>;

}  // namespace softlab::solver
