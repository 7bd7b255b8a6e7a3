// SPDX-License-Identifier: MIT
// Running a lab world for a number of steps through the one run loop (run/run_loop.hpp):
// timed, a blow-up caught as data, no stop on signals (a study is short and writes as it goes).
#pragma once

#include "run/run_loop.hpp"

#include <cmath>

namespace softlab::lab {

using Outcome = LoopOutcome;

template <class Real, class EveryStep>
Outcome run_steps(World<Real>& w, long long steps, EveryStep&& every_step) {
  return run_loop(w, steps, Advance::step, false, every_step);
}

template <class Real>
Outcome run_steps(World<Real>& w, long long steps) {
  return run_steps(w, steps, [](long long) {});
}

// Steps of length dt in `duration` (the lab's steps divide their durations exactly).
inline long long steps_for(double duration, double dt) { return std::llround(duration / dt); }

}  // namespace softlab::lab
