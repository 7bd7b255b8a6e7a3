// SPDX-License-Identifier: MIT
#include "solver/forces/fluid_strength.hpp"

#include "solver/forces/sph_force.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

namespace softlab::inline solver {

template <class Real>
double fluid_strength_per_k(const SoftBody<Real>& body) {
  double springs = 0;  // Σ_e l0_e²
  for (Real l : body.rest_length()) springs += static_cast<double>(l) * static_cast<double>(l);
  springs *= body.spec().ks;
  if (!(springs > 0)) return std::numeric_limits<double>::infinity();

  const double h = body.spec().sph_h, h2 = h * h, m = body.point_mass();
  const double poly6 = 315.0 / (64.0 * std::numbers::pi * std::pow(h, 9));
  const double spiky = 45.0 / (std::numbers::pi * std::pow(h, 6));
  const std::size_t n = body.size();
  const auto distance = [&](std::size_t i, std::size_t j) {
    return (body.x0()[i].template cast<double>() - body.x0()[j].template cast<double>()).norm();
  };
  std::vector<double> rho(n, m * poly6 * h2 * h2 * h2), d(n, 0.0);  // ρ_i (j = i included), D_i = δρ_i / ε
  for (std::size_t i = 0; i < n; ++i)
    for (Index j : body.neighbors.row(i)) {
      const double r = distance(i, j), q = h2 - r * r;
      rho[i] += m * poly6 * q * q * q;
      d[i] += m * 6.0 * poly6 * r * r * q * q;
    }
  double g = 0;  // W_f / (ε² k)
  for (std::size_t i = 0; i < n; ++i)
    for (Index j : body.neighbors.row(i)) {
      const double r = distance(i, j), q = h - r;
      g += m * m * (d[i] + d[j]) / (4.0 * rho[i] * rho[j]) * spiky * q * q * r;
    }
  return g / springs;
}

template <class Real>
double gas_constant_for_strength(const SoftBody<Real>& body, double strength) {
  const double per_k = fluid_strength_per_k(body);
  if (!(per_k > 0) || !std::isfinite(per_k)) {
    std::ostringstream msg;
    msg << "body '" << body.spec().name << "': body.sph.strength = " << strength
        << " needs springs to compare with (ks > 0) and points within h = " << body.spec().sph_h
        << " m of each other; give body.sph.k instead";
    throw InputError(msg.str());
  }
  return strength / per_k;
}

template double fluid_strength_per_k<float>(const SoftBody<float>&);
template double fluid_strength_per_k<double>(const SoftBody<double>&);
template double gas_constant_for_strength<float>(const SoftBody<float>&, double);
template double gas_constant_for_strength<double>(const SoftBody<double>&, double);

}  // namespace softlab::solver
