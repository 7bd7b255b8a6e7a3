// Running a lab world for a number of steps, timed, with a blow-up caught as data.
#pragma once

#include "solver/simulation_error.hpp"
#include "solver/world.hpp"

#include <chrono>
#include <string>

namespace softlab::lab {

struct Outcome {
  bool blew_up = false;
  long long steps_done = 0;
  std::string error;     // the blow-up message
  double seconds = 0;    // wall time of the steps
  [[nodiscard]] double ms_per_step() const { return steps_done ? 1e3 * seconds / double(steps_done) : 0.0; }
  [[nodiscard]] std::string status() const { return blew_up ? "blew_up" : "completed"; }
};

template <class Real, class EveryStep>
Outcome run_steps(World<Real>& w, long long steps, EveryStep&& every_step) {
  Outcome o;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    for (long long s = 0; s < steps; ++s) {
      w.step();
      ++o.steps_done;
      every_step(o.steps_done);
    }
  } catch (const SimulationError& e) {
    o.blew_up = true;
    o.error = e.what();
  }
  o.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return o;
}

template <class Real>
Outcome run_steps(World<Real>& w, long long steps) {
  return run_steps(w, steps, [](long long) {});
}

// Steps of length dt in `duration` (the lab's steps divide their durations exactly).
inline long long steps_for(double duration, double dt) { return std::llround(duration / dt); }

}  // namespace softlab::lab
