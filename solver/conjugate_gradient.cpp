#include "solver/conjugate_gradient.hpp"

#include <cmath>
#include <cstddef>
#include <limits>

namespace softlab {

namespace {

// Σ a_i b_i in 8 interleaved partial sums joined by a fixed tree: the same additions in the same
// order whatever width the compiler vectorises the loop to.
template <class Real>
Real dot(const Real* a, const Real* b, std::size_t n) {
  constexpr std::size_t kLanes = 8;
  Real lane[kLanes] = {};
  std::size_t i = 0;
  for (; i + kLanes <= n; i += kLanes)
    for (std::size_t k = 0; k < kLanes; ++k) lane[k] += a[i + k] * b[i + k];
  for (std::size_t k = 0; i < n; ++i, ++k) lane[k] += a[i] * b[i];
  return ((lane[0] + lane[4]) + (lane[1] + lane[5])) + ((lane[2] + lane[6]) + (lane[3] + lane[7]));
}

// y = A p, row by row: A is symmetric, so row c is column c of the column-major storage, summed
// in storage order (as Eigen's product with the transposed view does).
template <class Real>
void multiply(const Eigen::SparseMatrix<Real>& a, const Real* p, Real* y) {
  const int* outer = a.outerIndexPtr();
  const int* inner = a.innerIndexPtr();
  const Real* value = a.valuePtr();
  for (Eigen::Index c = 0; c < a.outerSize(); ++c) {
    Real s = 0;
    for (int k = outer[c]; k < outer[c + 1]; ++k) s += value[k] * p[inner[k]];
    y[c] = s;
  }
}

}  // namespace

template <class Real>
CgReport conjugate_gradient(const Eigen::SparseMatrix<Real>& a, const Eigen::Matrix<Real, Eigen::Dynamic, 1>& b,
                            Eigen::Matrix<Real, Eigen::Dynamic, 1>& x, Real tolerance, int max_iterations) {
  using Vector = Eigen::Matrix<Real, Eigen::Dynamic, 1>;
  const auto n = static_cast<std::size_t>(b.size());
  x = Vector::Zero(b.size());
  const Real b_norm2 = dot(b.data(), b.data(), n);
  if (b_norm2 == Real(0)) return {};
  Vector inverse_diagonal(b.size());
  for (Eigen::Index i = 0; i < b.size(); ++i) {
    const Real d = a.coeff(i, i);
    inverse_diagonal[i] = d != Real(0) ? Real(1) / d : Real(1);
  }
  const Real threshold = std::max(tolerance * tolerance * b_norm2, std::numeric_limits<Real>::min());
  Vector r = b;
  Real r_norm2 = b_norm2;
  int k = 0;
  if (r_norm2 >= threshold) {
    Vector z = inverse_diagonal.cwiseProduct(r), p = z, q(b.size());
    Real rz = dot(r.data(), z.data(), n);
    while (k < max_iterations) {
      multiply(a, p.data(), q.data());
      const Real step = rz / dot(p.data(), q.data(), n);
      for (std::size_t i = 0; i < n; ++i) {
        x[Eigen::Index(i)] += step * p[Eigen::Index(i)];
        r[Eigen::Index(i)] -= step * q[Eigen::Index(i)];
      }
      r_norm2 = dot(r.data(), r.data(), n);
      if (r_norm2 < threshold) break;
      z = inverse_diagonal.cwiseProduct(r);
      const Real rz_old = rz;
      rz = dot(r.data(), z.data(), n);
      const Real beta = rz / rz_old;
      for (std::size_t i = 0; i < n; ++i) p[Eigen::Index(i)] = z[Eigen::Index(i)] + beta * p[Eigen::Index(i)];
      ++k;
    }
  }
  return {k, std::sqrt(static_cast<double>(r_norm2) / static_cast<double>(b_norm2))};
}

template CgReport conjugate_gradient<float>(const Eigen::SparseMatrix<float>&, const Eigen::VectorXf&, Eigen::VectorXf&,
                                            float, int);
template CgReport conjugate_gradient<double>(const Eigen::SparseMatrix<double>&, const Eigen::VectorXd&,
                                             Eigen::VectorXd&, double, int);

}  // namespace softlab
