// SPDX-License-Identifier: MIT
#include "solver/forces/force_terms.hpp"

namespace softlab::inline solver {

double term_weight(const BodySpec& spec, std::size_t term) {
  const double Weights::*w = kForceTerms[term].weight;
  return w ? spec.weights.*w : 1.0;
}

double term_seconds(const PhaseTimes& times, std::size_t term) {
  const auto& phases = kForceTerms[term].phases;
  return times[phases[0]] + (phases[1] == Phase::step ? 0.0 : times[phases[1]]);
}

}  // namespace softlab::solver
