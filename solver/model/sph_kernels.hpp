// SPDX-License-Identifier: MIT
// The SPH kernels of Müller et al. 2003 at one support radius h (the seed's eqs. 2.21-2.27; the
// forces that use them are solver/forces/sph_force.hpp). A body's are computed once, when it is
// built, and kept in its settings.
//
//   W_poly6(r)    = 315 / (64 π h⁹) (h² − r²)³
//   ∇W_spiky(r)   = −45 / (π h⁶) (h − |r|)² r/|r|
//   ∇²W_visc(r)   = 45 / (π h⁶) (h − r)
#pragma once

#include <numbers>

namespace softlab::inline solver {

template <class Real>
struct SphKernels {
  Real h = 0, h2 = 0, poly6 = 0, spiky_grad = 0, visc_lap = 0;

  SphKernels() = default;
  explicit SphKernels(Real support) : h(support), h2(support * support) {
    const Real pi = std::numbers::pi_v<Real>;
    const Real h3 = h * h * h, h6 = h3 * h3, h9 = h6 * h3;
    poly6 = Real(315) / (Real(64) * pi * h9);
    spiky_grad = Real(45) / (pi * h6);
    visc_lap = Real(45) / (pi * h6);
  }
  [[nodiscard]] Real w_poly6(Real r2) const {
    const Real d = h2 - r2;
    return poly6 * d * d * d;
  }
};

}  // namespace softlab::solver
