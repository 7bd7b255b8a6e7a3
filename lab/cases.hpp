// SPDX-License-Identifier: MIT
// The accuracy lab's test cases: small, fully specified worlds whose trajectories the studies
// compare across integrators, time steps, precisions and model variants.
#pragma once

#include "solver/scene/library.hpp"  // blob_body, one_body_scene
#include "solver/world/world.hpp"

#include <string>
#include <vector>

namespace softlab::lab {

enum class CaseKind {
  spring_chain,        // 10 points, 9 springs, stretched 10 % and plucked; no gravity
  pressurised_sphere,  // 642-point icosphere, springs + gas pressure, released at rest size
  falling_sphere,      // the default scene: the seed's 1,986-point sphere, every force on
};

struct Case {
  std::string name;
  CaseKind kind;
  double duration;          // simulated seconds compared
  std::vector<double> dts;  // steps tried; each divides `duration` exactly (powers of two)
  double default_dt;        // the step the precision study uses
};

// The three cases of the integrator study; `quick` shortens them for the test suite.
[[nodiscard]] std::vector<Case> error_cases(bool quick);

// A world for `c` with the given integrator, step and CG tolerance (backward Euler).
template <class Real>
[[nodiscard]] World<Real> make_case_world(const Case& c, std::string integrator, double dt, double cg_tolerance = 1e-6);

// Every body's positions, concatenated, in double.
template <class Real>
[[nodiscard]] std::vector<Vec3d> positions(const World<Real>& w);

// Root-mean-square and largest distance between two position sets of equal size.
struct PositionError {
  double rms = 0, max = 0;
};
[[nodiscard]] PositionError position_error(const std::vector<Vec3d>& a, const std::vector<Vec3d>& b);

// Total mechanical energy of a world without gravity or colliders: kinetic, α-weighted spring
// potential, and the gas potential −γ N ln V of eq. 3.57 (exact for enclosed volume and a third
// of each triangle's area per corner, whose forces are its negative gradient).
template <class Real>
[[nodiscard]] double mechanical_energy(const World<Real>& w);

}  // namespace softlab::lab
