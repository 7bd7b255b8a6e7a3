// SPDX-License-Identifier: MIT
// Eq. 3.1 as one table: F_i = α F_body,i + β F_fluid,i + γ F_volume,i + ε F_added,i + δ F_gravity,i,
// then what the colliders did. F_added is the term a program registered and the body named
// (added_term.hpp): none in the seed's model, so ε F_added is 0 unless a scene asks for it. The world's step
// (World::forces_into), the force budget, the variants study, the budget's CSV columns and `softlab list` read the
// terms from here, in this order. Adding a term is its file pair in this folder (its force and a `..._term` pass with
// the TermCall signature), its #include and one line of kForceTerms; its weight is a field of Weights and a scene key.
//
// How the world evaluates a body's terms at one state:
//   * the pass terms run in table order; the first overwrites f (no zeroing pass), the rest add;
//     an integrator that owns a term (`owned_by_scheme`: implicit springs, constraints) leaves it
//     out, and f is zeroed in its stead;
//   * a constant term (gravity) is one force for every point: the last pass that runs adds it in
//     the same sweep when it takes a constant (`takes_constant`), else it gets a pass of its own.
//     The sum keeps its order, and so its bits;
//   * the response term (collision) is no force evaluation: the budget measures m Δv / dt of the
//     step's collision phase.
// Each term times its own phases (the CSV's ms_* columns).
#pragma once

#include "solver/forces/added_term.hpp"
#include "solver/forces/gravity_force.hpp"
#include "solver/forces/pressure_force.hpp"
#include "solver/forces/sph_force.hpp"
#include "solver/forces/spring_force.hpp"
#include "solver/forces/term_call.hpp"

#include <array>
#include <cstddef>
#include <string_view>

namespace softlab::inline solver {

enum class TermKind { pass, constant, response };

struct ForceTermInfo {
  std::string_view name;
  std::string_view doc;
  TermKind kind;
  std::array<Phase, 2> phases;                    // the phases that compute it (the second: Phase::step for none)
  double Weights::*weight;                        // its weight in eq. 3.1; null for the response (weight 1)
  bool owned_by_scheme;                           // an integrator that owns the springs leaves it out
  bool (*active)(const BodySpec&, double gas_n);  // whether a body computes it, given its gas amount now
  bool (*takes_constant)(const BodyTopology&);    // whether its pass can add a constant at every point
  TermPass<float> pass_float;
  TermPass<double> pass_double;
  TermConstant<float> constant_float;
  TermConstant<double> constant_double;

  template <class Real>
  [[nodiscard]] TermPass<Real> pass() const {
    if constexpr (std::is_same_v<Real, float>)
      return pass_float;
    else
      return pass_double;
  }
  template <class Real>
  [[nodiscard]] TermConstant<Real> constant() const {
    if constexpr (std::is_same_v<Real, float>)
      return constant_float;
    else
      return constant_double;
  }
};

namespace terms {
constexpr bool always(const BodySpec&, double) { return true; }
constexpr bool never(const BodyTopology&) { return false; }
constexpr bool any(const BodyTopology&) { return true; }
}  // namespace terms

// In eq. 3.1's order; the response last.
inline constexpr std::array kForceTerms{
    ForceTermInfo{"body",
                  "alpha F_body: springs and damping (eqs. 3.49-3.51)",
                  TermKind::pass,
                  {Phase::spring, Phase::step},
                  &Weights::alpha,
                  true,
                  terms::always,
                  terms::any,
                  spring_term<float>,
                  spring_term<double>,
                  nullptr,
                  nullptr},
    ForceTermInfo{"fluid",
                  "beta F_fluid: SPH between the surface points (eqs. 3.52-3.56)",
                  TermKind::pass,
                  {Phase::neighbors, Phase::sph},
                  &Weights::beta,
                  false,
                  [](const BodySpec& s, double) { return s.weights.beta > 0; },
                  terms::never,
                  sph_term<float>,
                  sph_term<double>,
                  nullptr,
                  nullptr},
    ForceTermInfo{"volume",
                  "gamma F_volume: the ideal gas inside, P = N / V (eq. 3.57)",
                  TermKind::pass,
                  {Phase::pressure, Phase::step},
                  &Weights::gamma,
                  false,
                  [](const BodySpec& s, double gas) { return s.weights.gamma > 0 && gas > 0; },
                  [](const BodyTopology& t) { return t.caps.empty(); },
                  pressure_term<float>,
                  pressure_term<double>,
                  nullptr,
                  nullptr},
    ForceTermInfo{"added",
                  "epsilon F_added: the force term a program registered and the body names (added_term)",
                  TermKind::pass,
                  {Phase::added, Phase::step},
                  &Weights::epsilon,
                  false,
                  [](const BodySpec& s, double) { return !s.added_term.empty() && s.weights.epsilon > 0; },
                  terms::never,
                  added_term<float>,
                  added_term<double>,
                  nullptr,
                  nullptr},
    ForceTermInfo{"gravity",
                  "delta F_gravity: m g (eq. 3.58)",
                  TermKind::constant,
                  {Phase::gravity, Phase::step},
                  &Weights::delta,
                  false,
                  [](const BodySpec& s, double) { return s.weights.delta > 0; },
                  terms::never,
                  gravity_term<float>,
                  gravity_term<double>,
                  gravity_constant<float>,
                  gravity_constant<double>},
    ForceTermInfo{"collision",
                  "the colliders' and the other bodies' response, m dv / dt of the collision phase",
                  TermKind::response,
                  {Phase::collide, Phase::step},
                  nullptr,
                  false,
                  terms::always,
                  terms::never,
                  nullptr,
                  nullptr,
                  nullptr,
                  nullptr},
};
inline constexpr std::size_t kForceTermCount = kForceTerms.size();

// The index of the term called `name` (a compile-time constant where the name is one).
[[nodiscard]] constexpr std::size_t term_index(std::string_view name) {
  for (std::size_t t = 0; t < kForceTermCount; ++t)
    if (kForceTerms[t].name == name) return t;
  return kForceTermCount;
}

// The weight a term carries in a body's eq. 3.1 (the response: 1).
[[nodiscard]] double term_weight(const BodySpec& spec, std::size_t term);
// The wall time of the phases that compute a term (what skipping it would save).
[[nodiscard]] double term_seconds(const PhaseTimes& times, std::size_t term);

}  // namespace softlab::solver
