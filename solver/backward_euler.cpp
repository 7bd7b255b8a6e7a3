#include "solver/backward_euler.hpp"

#include "solver/parallel.hpp"

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCore>

namespace softlab {

template <class Real>
void BackwardEuler<Real>::advance(SoftBody<Real>& body, Real dt, const ForceEval<Real>& eval) {
  using Matrix3 = Eigen::Matrix<Real, 3, 3>;
  using Vector = Eigen::Matrix<Real, Eigen::Dynamic, 1>;
  eval(body.x, body.v, body.f);
  const std::size_t n = body.size();
  const Real alpha = static_cast<Real>(body.spec.weights.alpha);
  const Real ks = alpha * static_cast<Real>(body.spec.ks);
  const Real kd = alpha * static_cast<Real>(body.spec.kd);
  const bool axial = body.spec.damping == DampingForm::axial;

  std::vector<Eigen::Triplet<Real>> a_triplets, k_triplets;
  a_triplets.reserve(n * 3 + body.topology.edges.size() * 36);
  k_triplets.reserve(n * 3 + body.topology.edges.size() * 36);
  for (std::size_t i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c)
      a_triplets.emplace_back(int(3 * i + c), int(3 * i + c), body.point_mass);
  const auto add_block = [](std::vector<Eigen::Triplet<Real>>& t, Index r, Index c, const Matrix3& m) {
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) t.emplace_back(int(3 * r + a), int(3 * c + b), m(a, b));
  };
  for (std::size_t e = 0; e < body.topology.edges.size(); ++e) {
    const auto [a, b] = body.topology.edges[e];
    const Vec3<Real> d = body.x[b] - body.x[a];
    const Real len = d.norm();
    Matrix3 ke = Matrix3::Zero(), de = Matrix3::Zero();
    if (len > Real(0)) {
      const Vec3<Real> u = d / len;
      const Matrix3 uu = u * u.transpose();
      const Real transverse = std::max(Real(0), Real(1) - body.rest_length[e] / len);
      ke = ks * (uu + transverse * (Matrix3::Identity() - uu));
      if (axial) de = kd * uu;
    }
    if (!axial) de = kd * dt * Matrix3::Identity();
    // ∂F_a/∂x_b = K_e, ∂F_a/∂x_a = −K_e (and the same for b); likewise for damping.
    const Matrix3 s = dt * de + dt * dt * ke;  // block of −(h D + h² K) on the diagonal
    add_block(a_triplets, a, a, s);
    add_block(a_triplets, b, b, s);
    add_block(a_triplets, a, b, -s);
    add_block(a_triplets, b, a, -s);
    add_block(k_triplets, a, a, -ke);
    add_block(k_triplets, b, b, -ke);
    add_block(k_triplets, a, b, ke);
    add_block(k_triplets, b, a, ke);
  }
  const int dim = int(3 * n);
  Eigen::SparseMatrix<Real> A(dim, dim), K(dim, dim);
  A.setFromTriplets(a_triplets.begin(), a_triplets.end());
  K.setFromTriplets(k_triplets.begin(), k_triplets.end());

  const Eigen::Map<const Vector> f(body.f[0].data(), dim), v(body.v[0].data(), dim);
  const Vector rhs = dt * (f + dt * (K * v));
  Eigen::ConjugateGradient<Eigen::SparseMatrix<Real>, Eigen::Lower | Eigen::Upper> cg;
  cg.setTolerance(static_cast<Real>(settings_.cg_tolerance));
  cg.setMaxIterations(settings_.cg_max_iterations);
  cg.compute(A);
  const Vector dv = cg.solve(rhs);
  iterations_ = static_cast<int>(cg.iterations());
  error_ = static_cast<double>(cg.error());

  parallel_for_points(n, [&](std::size_t i) {
    body.v[i] += dv.template segment<3>(Eigen::Index(3 * i));
    body.x[i] += dt * body.v[i];
  });
}

template class BackwardEuler<float>;
template class BackwardEuler<double>;

}  // namespace softlab
