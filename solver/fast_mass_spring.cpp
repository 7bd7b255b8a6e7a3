#include "solver/fast_mass_spring.hpp"

#include "solver/parallel.hpp"
#include "solver/simulation_error.hpp"

#include <cmath>
#include <string>

namespace softlab {

template <class Real>
void FastMassSpring<Real>::factor(const SoftBody<Real>& body, double dt, double k, double c) {
  const auto n = static_cast<Eigen::Index>(body.size());
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(4 * body.topology().edges.size());
  for (const auto& [a, b] : body.topology().edges) {
    entries.emplace_back(Eigen::Index(a), Eigen::Index(a), 1.0);
    entries.emplace_back(Eigen::Index(b), Eigen::Index(b), 1.0);
    entries.emplace_back(Eigen::Index(a), Eigen::Index(b), -1.0);
    entries.emplace_back(Eigen::Index(b), Eigen::Index(a), -1.0);
  }
  laplacian_ = Eigen::SparseMatrix<double>(n, n);
  laplacian_.setFromTriplets(entries.begin(), entries.end());
  Eigen::SparseMatrix<double> mass(n, n);
  mass.setIdentity();
  mass *= static_cast<double>(body.point_mass);
  const Eigen::SparseMatrix<double> system = mass + (dt * dt * k + dt * c) * laplacian_;
  solver_ = std::make_unique<Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>>(system);
  if (solver_->info() != Eigen::Success)
    throw SimulationError("fast_mass_spring: the factorisation of M + (h^2 k + h c) L failed for body '" +
                          body.spec.name + "'");
  factored_ = body.shape.get();
  dt_ = dt, k_ = k, c_ = c, mass_ = static_cast<double>(body.point_mass);
  ++factorisations_;
}

template <class Real>
void FastMassSpring<Real>::advance(SoftBody<Real>& body, Real dt, const ForceEval<Real>& eval) {
  const std::size_t n = body.size();
  const std::vector<Edge>& edges = body.topology().edges;
  const double h = static_cast<double>(dt);
  const double alpha = body.spec.weights.alpha;
  const double k = alpha * body.spec.ks;
  double c = alpha * body.spec.kd;
  if (body.spec.damping == DampingForm::isotropic) c *= h;
  if (factored_ != body.shape.get() || h != dt_ || k != k_ || c != c_ ||
      static_cast<double>(body.point_mass) != mass_)
    factor(body, h, k, c);

  eval(body.x, body.v, body.f);  // everything but the springs
  const double m = static_cast<double>(body.point_mass);
  const auto rows = static_cast<Eigen::Index>(n);
  y_.resize(rows, 3);
  Matrix xn(rows, 3);
  for (std::size_t i = 0; i < n; ++i)
    for (int j = 0; j < 3; ++j) {
      const auto r = Eigen::Index(i);
      xn(r, j) = static_cast<double>(body.x[i][j]);
      y_(r, j) = xn(r, j) + h * static_cast<double>(body.v[i][j]) + h * h / m * static_cast<double>(body.f[i][j]);
    }
  const Matrix fixed = m * y_ + (h * c) * (laplacian_ * xn);  // M y + h c L x_n
  x_ = y_;
  d_.resize(static_cast<Eigen::Index>(edges.size()), 3);
  const Csr& ends = body.shape->spring_ends;
  for (int it = 0; it < iterations_; ++it) {
    parallel_for_blocks(edges.size(), [&](std::size_t begin, std::size_t end) {  // local
      for (std::size_t e = begin; e < end; ++e) {
        const auto r = Eigen::Index(e);
        const Eigen::RowVector3d diff = x_.row(Eigen::Index(edges[e][1])) - x_.row(Eigen::Index(edges[e][0]));
        const double len = diff.norm();
        d_.row(r) = len > 0 ? (static_cast<double>(body.rest_length[e]) / len * diff).eval() : Eigen::RowVector3d::Zero();
      }
    });
    rhs_ = fixed;
    parallel_for_blocks(n, [&](std::size_t begin, std::size_t end) {  // + h² k J d, gathered
      for (std::size_t i = begin; i < end; ++i) {
        Eigen::RowVector3d s = Eigen::RowVector3d::Zero();
        for (Index q = ends.offsets[i]; q < ends.offsets[i + 1]; ++q) {
          const Index item = ends.items[q];
          const Eigen::Index e = Eigen::Index(item >> 1);
          if (item & 1) s += d_.row(e);  // i is the second end: + d_e
          else s -= d_.row(e);
        }
        rhs_.row(Eigen::Index(i)) += (h * h * k) * s;
      }
    });
    x_ = solver_->solve(rhs_);  // global
  }
  const double inv_h = 1.0 / h;
  parallel_for_points(n, [&](std::size_t i) {
    for (int j = 0; j < 3; ++j) {
      const auto r = Eigen::Index(i);
      body.v[i][j] = static_cast<Real>((x_(r, j) - xn(r, j)) * inv_h);
      body.x[i][j] = static_cast<Real>(x_(r, j));
    }
  });
}

template class FastMassSpring<float>;
template class FastMassSpring<double>;

}  // namespace softlab
