// SPDX-License-Identifier: MIT
#include "solver/integrators/fast_mass_spring.hpp"

#include "core/errors.hpp"
#include "solver/kernels/parallel.hpp"

#include <Eigen/SparseCholesky>

#include <cmath>
#include <string>

namespace softlab::inline solver {

template <class Real>
void FastMassSpring<Real>::factor(const SoftBody<Real>& body, double dt, double k, double c) {
  const auto n = static_cast<Eigen::Index>(body.size());
  const double m = static_cast<double>(body.point_mass()), s = dt * dt * k + dt * c;
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(4 * body.topology().edges.size() + body.size());
  for (Eigen::Index i = 0; i < n; ++i) entries.emplace_back(i, i, m);
  for (const auto& [a, b] : body.topology().edges) {  // M + s L
    entries.emplace_back(Eigen::Index(a), Eigen::Index(a), s);
    entries.emplace_back(Eigen::Index(b), Eigen::Index(b), s);
    entries.emplace_back(Eigen::Index(a), Eigen::Index(b), -s);
    entries.emplace_back(Eigen::Index(b), Eigen::Index(a), -s);
  }
  Eigen::SparseMatrix<double> system(n, n);
  system.setFromTriplets(entries.begin(), entries.end());
  const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(system);
  if (ldlt.info() != Eigen::Success)
    throw SimulationError("fast_mass_spring: the factorisation of M + (dt^2 k + dt c) L failed for body '" +
                          body.spec().name + "'");
  const auto l_view = ldlt.matrixL();
  const Eigen::SparseMatrix<double>& l = l_view.nestedExpression();  // unit lower: no diagonal stored
  const auto& p = ldlt.permutationP().indices();
  perm_.assign(p.data(), p.data() + n);
  lp_.assign(l.outerIndexPtr(), l.outerIndexPtr() + n + 1);
  li_.assign(l.innerIndexPtr(), l.innerIndexPtr() + l.nonZeros());
  lx_.assign(l.valuePtr(), l.valuePtr() + l.nonZeros());
  const Eigen::VectorXd d = ldlt.vectorD();
  d_.assign(d.data(), d.data() + n);
  factored_ = body.shape.get();
  dt_ = dt, k_ = k, c_ = c, mass_ = m;
  ++factorisations_;
}

template <class Real>
void FastMassSpring<Real>::solve(std::vector<V3>& b) {
  const std::size_t n = b.size();
  std::vector<V3>& y = work_;
  y.resize(n);
  for (std::size_t i = 0; i < n; ++i) y[std::size_t(perm_[i])] = b[i];  // y = P b
  for (std::size_t j = 0; j < n; ++j)                                   // y ← L⁻¹ y
    for (int p = lp_[j]; p < lp_[j + 1]; ++p) y[std::size_t(li_[std::size_t(p)])] -= lx_[std::size_t(p)] * y[j];
  for (std::size_t j = 0; j < n; ++j) y[j] /= d_[j];  // y ← D⁻¹ y
  for (std::size_t j = n; j-- > 0;) {                 // y ← L⁻ᵀ y
    V3 s = y[j];
    for (int p = lp_[j]; p < lp_[j + 1]; ++p) s -= lx_[std::size_t(p)] * y[std::size_t(li_[std::size_t(p)])];
    y[j] = s;
  }
  for (std::size_t i = 0; i < n; ++i) b[i] = y[std::size_t(perm_[i])];  // b = Pᵀ y
}

template <class Real>
void FastMassSpring<Real>::advance(SoftBody<Real>& body, Real dt, const ForceEval<Real>& eval) {
  const std::size_t n = body.size();
  const std::vector<Edge>& edges = body.topology().edges;
  const double step = static_cast<double>(dt);  // dt, in double
  const double alpha = body.spec().weights.alpha;
  const double k = alpha * body.spec().ks;
  double c = alpha * body.spec().kd;
  if (body.spec().damping == DampingForm::isotropic) c *= step;
  if (factored_ != body.shape.get() || step != dt_ || k != k_ || c != c_ ||
      static_cast<double>(body.point_mass()) != mass_)
    factor(body, step, k, c);

  eval(body.x, body.v, body.f);  // everything but the springs
  const double m = static_cast<double>(body.point_mass());
  const Csr& ends = body.shape->spring_ends;
  // Σ over point i's springs of ±q_e (+ where i is the spring's second end), in incidence order.
  const auto gather = [&ends](std::size_t i, const auto& q) {
    V3 s = V3::Zero();
    for (Index p = ends.offsets[i]; p < ends.offsets[i + 1]; ++p) {
      const Index item = ends.items[p];
      if (item & 1)
        s += q(item >> 1);
      else
        s -= q(item >> 1);
    }
    return s;
  };
  xn_.resize(n);
  x_.resize(n);
  fixed_.resize(n);
  rhs_.resize(n);
  dir_.resize(edges.size());
  parallel_for_points(n, [&](std::size_t i) {
    xn_[i] = body.x[i].template cast<double>();
    x_[i] =
        xn_[i] + step * body.v[i].template cast<double>() + (step * step / m) * body.f[i].template cast<double>();  // y
  });
  // M y + dt c L x_n, with (L x)_i = Σ ±(x_b − x_a) over i's springs = Σ_j (x_i − x_j).
  parallel_for_points(n, [&](std::size_t i) {
    const V3 lx = gather(i, [&](Index e) { return V3(xn_[edges[e][1]] - xn_[edges[e][0]]); });
    fixed_[i] = m * x_[i] + (step * c) * lx;
  });
  for (int it = 0; it < iterations_; ++it) {
    parallel_for_blocks(edges.size(), [&](std::size_t begin, std::size_t end) {  // local
      for (std::size_t e = begin; e < end; ++e) {
        const V3 diff = x_[edges[e][1]] - x_[edges[e][0]];
        const double len = diff.norm();
        dir_[e] = len > 0 ? V3(static_cast<double>(body.rest_length()[e]) / len * diff) : V3::Zero();
      }
    });
    parallel_for_points(n, [&](std::size_t i) {  // + dt² k J d, gathered
      rhs_[i] = fixed_[i] + (step * step * k) * gather(i, [&](Index e) { return dir_[e]; });
    });
    solve(rhs_);  // global
    x_.swap(rhs_);
  }
  const double inv_dt = 1.0 / step;
  parallel_for_points(n, [&](std::size_t i) {
    body.v[i] = ((x_[i] - xn_[i]) * inv_dt).template cast<Real>();
    body.x[i] = x_[i].template cast<Real>();
  });
}

template class FastMassSpring<float>;
template class FastMassSpring<double>;

}  // namespace softlab::solver
