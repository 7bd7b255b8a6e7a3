// Jacobi-preconditioned conjugate gradient for the symmetric positive definite systems of the
// implicit integrators. It is Eigen's ConjugateGradient with its DiagonalPreconditioner step
// for step (the same stopping rule ‖r‖² < max(tol²‖b‖², DBL_MIN), the same iteration count and
// error), except that every dot product sums in one fixed order. Eigen's packet reductions sum
// in 2, 4 or 8 lanes depending on the instruction set, so the same build flags on an AVX2 and
// an AVX-512 machine gave different trajectories; here the bits are the same on every ISA.
#pragma once

#include <Eigen/SparseCore>

namespace softlab {

struct CgReport {
  int iterations = 0;
  double error = 0;  // ‖b − A x‖ / ‖b‖ at the end (0 when b = 0)
};

// Solves A x = b from x = 0. A: symmetric, both triangles stored, compressed column-major.
template <class Real>
CgReport conjugate_gradient(const Eigen::SparseMatrix<Real>& a, const Eigen::Matrix<Real, Eigen::Dynamic, 1>& b,
                            Eigen::Matrix<Real, Eigen::Dynamic, 1>& x, Real tolerance, int max_iterations);

}  // namespace softlab
