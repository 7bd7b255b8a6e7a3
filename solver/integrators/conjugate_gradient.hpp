// SPDX-License-Identifier: MIT
// Preconditioned conjugate gradient for the symmetric positive definite systems of the implicit
// integrators. With the Jacobi preconditioner from x = 0 it is Eigen's ConjugateGradient with
// its DiagonalPreconditioner step for step (the same stopping rule ‖r‖² < max(tol²‖b‖², DBL_MIN),
// the same iteration count and error), except that every dot product sums in one fixed order.
// Eigen's packet reductions sum in 2, 4 or 8 lanes depending on the instruction set, so the same
// build flags on an AVX2 and an AVX-512 machine gave different trajectories; here the bits are
// the same on every ISA.
//
// Two ways to fewer iterations (backward Euler's defaults):
//   block Jacobi  z_i = A_ii⁻¹ r_i over each point's 3×3 diagonal block, which holds the
//                 springs' direction (a spring stiff along d̂ and soft across it is one block);
//   incomplete    Eigen's IncompleteCholesky (zero fill-in, diagonal scaling, Lin–Moré shift)
//   Cholesky      of A in its own ordering, factored on every solve: fewer iterations, each
//                 dearer; block Jacobi stands in when the factorisation fails;
//   warm start    x starts from the caller's guess (the last step's Δv), so a step like the
//                 last one starts near its answer. The stopping rule stays relative to ‖b‖,
//                 the residual of the zero guess, so every variant stops at the same accuracy.
#pragma once

#include "solver/integrators/table.hpp"  // CgPreconditioner

#include <Eigen/SparseCore>

namespace softlab::inline solver {

struct CgReport {
  int iterations = 0;
  double error = 0;  // ‖b − A x‖ / ‖b‖ at the end (0 when b = 0)
};

struct CgOptions {
  double tolerance = 1e-6;  // on ‖b − A x‖ / ‖b‖
  int max_iterations = 200;
  CgPreconditioner preconditioner = CgPreconditioner::jacobi;
  bool warm_start = false;  // start from x as passed (when its size is b's); else from 0
};

// Solves A x = b. A: symmetric, both triangles stored, compressed column-major; block Jacobi
// needs its size to be a multiple of 3.
template <class Real>
CgReport conjugate_gradient(const Eigen::SparseMatrix<Real>& a, const Eigen::Matrix<Real, Eigen::Dynamic, 1>& b,
                            Eigen::Matrix<Real, Eigen::Dynamic, 1>& x, const CgOptions& options);

// Jacobi from x = 0 (Eigen's ConjugateGradient, in a fixed summation order).
template <class Real>
CgReport conjugate_gradient(const Eigen::SparseMatrix<Real>& a, const Eigen::Matrix<Real, Eigen::Dynamic, 1>& b,
                            Eigen::Matrix<Real, Eigen::Dynamic, 1>& x, Real tolerance, int max_iterations) {
  return conjugate_gradient(a, b, x, CgOptions{static_cast<double>(tolerance), max_iterations});
}

}  // namespace softlab::solver
