// SPDX-License-Identifier: MIT
// What one term of eq. 3.1 is handed when it is evaluated (solver/forces/force_terms.hpp): the
// body at a state (x, v), the force array to add to, the term's weight, and what the world lets
// a pass carry with it.
#pragma once

#include "solver/kernels/phase_times.hpp"
#include "solver/model/soft_body.hpp"

#include <optional>
#include <span>

namespace softlab::inline solver {

template <class Real>
struct PressureGather;

template <class Real>
struct TermCall {
  SoftBody<Real>& body;
  std::span<const Vec3<Real>> x, v;
  std::span<Vec3<Real>> f;         // the term adds to it; the table's first pass overwrites it
  Real weight;                     // the term's weight in eq. 3.1 (α, β, γ, δ)
  Real dt;                         // the step (the seed's damping form reads it)
  Vec3<Real> gravity;              // the scene's g
  std::optional<Vec3<Real>> plus;  // a force to add at every point in the same pass (the constant term's)
  PressureGather<Real>* deferred;  // not null: leave the per-point gather to the caller (the gas term)
  PhaseTimes& times;               // the term times its own phases
  bool x_checked = false;          // x is the state the world checked at the end of the last step
};

// A pass over the points that adds the term's weighted force to f.
template <class Real>
using TermPass = void (*)(const TermCall<Real>&);
// A force the same at every point (gravity), for the last pass to add.
template <class Real>
using TermConstant = Vec3<Real> (*)(const TermCall<Real>&);

}  // namespace softlab::solver
