// SPDX-License-Identifier: MIT
#include "solver/integrators/conjugate_gradient.hpp"

#include <Eigen/IterativeLinearSolvers>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

namespace softlab::inline solver {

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

// z = P⁻¹ r for the chosen preconditioner, its inverse blocks precomputed.
template <class Real>
class Preconditioner {
 public:
  Preconditioner(const Eigen::SparseMatrix<Real>& a, CgPreconditioner kind) : kind_(kind) {
    const Eigen::Index n = a.rows();
    if (kind == CgPreconditioner::incomplete_cholesky) {
      cholesky_.compute(a);
      if (cholesky_.info() == Eigen::Success) return;
      kind_ = CgPreconditioner::block_jacobi;  // not positive definite enough: the blocks instead
    }
    if (kind_ == CgPreconditioner::none) return;
    if (kind_ == CgPreconditioner::jacobi) {
      inverse_.resize(static_cast<std::size_t>(n));
      for (Eigen::Index i = 0; i < n; ++i) {
        const Real d = a.coeff(i, i);
        inverse_[static_cast<std::size_t>(i)] = d != Real(0) ? Real(1) / d : Real(1);
      }
      return;
    }
    inverse_.resize(static_cast<std::size_t>(3 * n));  // per point: 9 entries, row-major
    for (Eigen::Index p = 0; p < n / 3; ++p) {
      Eigen::Matrix<Real, 3, 3> block = Eigen::Matrix<Real, 3, 3>::Zero();
      for (int c = 0; c < 3; ++c) {  // column 3p + c: its rows 3p … 3p + 2 are stored in a run
        const Eigen::Index col = 3 * p + c;
        const int* first = a.innerIndexPtr() + a.outerIndexPtr()[col];
        const int* last = a.innerIndexPtr() + a.outerIndexPtr()[col + 1];
        for (const int* k = std::lower_bound(first, last, int(3 * p)); k != last && *k < 3 * p + 3; ++k)
          block(*k - 3 * p, c) = a.valuePtr()[k - a.innerIndexPtr()];
      }
      // The inverse by cofactors, written out (the same bits on every ISA).
      const Real c00 = block(1, 1) * block(2, 2) - block(1, 2) * block(2, 1);
      const Real c01 = block(1, 2) * block(2, 0) - block(1, 0) * block(2, 2);
      const Real c02 = block(1, 0) * block(2, 1) - block(1, 1) * block(2, 0);
      const Real det = block(0, 0) * c00 + block(0, 1) * c01 + block(0, 2) * c02;
      Real* m = inverse_.data() + 9 * p;
      if (det == Real(0)) {
        for (int k = 0; k < 9; ++k) m[k] = k % 4 == 0 ? Real(1) : Real(0);
        continue;
      }
      const Real inv = Real(1) / det;
      m[0] = c00 * inv;
      m[1] = (block(0, 2) * block(2, 1) - block(0, 1) * block(2, 2)) * inv;
      m[2] = (block(0, 1) * block(1, 2) - block(0, 2) * block(1, 1)) * inv;
      m[3] = c01 * inv;
      m[4] = (block(0, 0) * block(2, 2) - block(0, 2) * block(2, 0)) * inv;
      m[5] = (block(0, 2) * block(1, 0) - block(0, 0) * block(1, 2)) * inv;
      m[6] = c02 * inv;
      m[7] = (block(0, 1) * block(2, 0) - block(0, 0) * block(2, 1)) * inv;
      m[8] = (block(0, 0) * block(1, 1) - block(0, 1) * block(1, 0)) * inv;
    }
  }

  void apply(const Real* r, Real* z, std::size_t n) const {
    if (kind_ == CgPreconditioner::incomplete_cholesky) {
      const Eigen::Map<const Vector> rv(r, Eigen::Index(n));
      Eigen::Map<Vector>(z, Eigen::Index(n)) = cholesky_.solve(rv);
      return;
    }
    if (kind_ == CgPreconditioner::none) {
      std::copy(r, r + n, z);
      return;
    }
    if (kind_ == CgPreconditioner::jacobi) {
      for (std::size_t i = 0; i < n; ++i) z[i] = inverse_[i] * r[i];
      return;
    }
    for (std::size_t p = 0; p + 2 < n; p += 3) {
      const Real* m = inverse_.data() + 3 * p;
      for (std::size_t i = 0; i < 3; ++i)
        z[p + i] = m[3 * i] * r[p] + m[3 * i + 1] * r[p + 1] + m[3 * i + 2] * r[p + 2];
    }
  }

 private:
  using Vector = Eigen::Matrix<Real, Eigen::Dynamic, 1>;
  CgPreconditioner kind_;
  std::vector<Real> inverse_;
  Eigen::IncompleteCholesky<Real, Eigen::Lower, Eigen::NaturalOrdering<int>> cholesky_;
};

}  // namespace

template <class Real>
CgReport conjugate_gradient(const Eigen::SparseMatrix<Real>& a, const Eigen::Matrix<Real, Eigen::Dynamic, 1>& b,
                            Eigen::Matrix<Real, Eigen::Dynamic, 1>& x, const CgOptions& options) {
  using Vector = Eigen::Matrix<Real, Eigen::Dynamic, 1>;
  const auto n = static_cast<std::size_t>(b.size());
  if (!options.warm_start || x.size() != b.size()) x = Vector::Zero(b.size());
  const Real b_norm2 = dot(b.data(), b.data(), n);
  if (b_norm2 == Real(0)) {
    x.setZero();
    return {};
  }
  const Preconditioner<Real> precondition(a, options.preconditioner);
  const auto tolerance = static_cast<Real>(options.tolerance);
  const Real threshold = std::max(tolerance * tolerance * b_norm2, std::numeric_limits<Real>::min());
  Vector r = b, q(b.size());
  if (options.warm_start && x.size() == b.size()) {
    multiply(a, x.data(), q.data());
    for (std::size_t i = 0; i < n; ++i) r[Eigen::Index(i)] -= q[Eigen::Index(i)];
  }
  Real r_norm2 = dot(r.data(), r.data(), n);
  int k = 0;
  if (r_norm2 >= threshold) {
    Vector z(b.size());
    precondition.apply(r.data(), z.data(), n);
    Vector p = z;
    Real rz = dot(r.data(), z.data(), n);
    while (k < options.max_iterations) {
      multiply(a, p.data(), q.data());
      const Real step = rz / dot(p.data(), q.data(), n);
      for (std::size_t i = 0; i < n; ++i) {
        x[Eigen::Index(i)] += step * p[Eigen::Index(i)];
        r[Eigen::Index(i)] -= step * q[Eigen::Index(i)];
      }
      r_norm2 = dot(r.data(), r.data(), n);
      if (r_norm2 < threshold) break;
      precondition.apply(r.data(), z.data(), n);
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
                                            const CgOptions&);
template CgReport conjugate_gradient<double>(const Eigen::SparseMatrix<double>&, const Eigen::VectorXd&,
                                             Eigen::VectorXd&, const CgOptions&);

}  // namespace softlab::solver
