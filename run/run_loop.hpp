// SPDX-License-Identifier: MIT
// The one loop that advances a world: `count` times (a frame or a step each), timed, with a
// blow-up turned into data (every sink has seen every finished advance) and, when asked, a
// stop between two advances on Ctrl-C or SIGTERM. The runner (frames and their outputs), the
// sweep and the accuracy lab (steps) all run through it.
#pragma once

#include "core/errors.hpp"
#include "run/stop_signal.hpp"
#include "solver/world/world.hpp"

#include <chrono>
#include <string>
#include <string_view>

namespace softlab::inline run {

// How a run, a loop or a sweep's run ended, as the summaries and the CSVs name it.
inline constexpr std::string_view kCompleted = "completed", kInterrupted = "interrupted", kBlewUp = "blew_up";
[[nodiscard]] constexpr std::string_view status_name(bool blew_up, int interrupted_by) {
  return blew_up ? kBlewUp : interrupted_by ? kInterrupted : kCompleted;
}

struct LoopOutcome {
  long long done = 0;  // advances completed
  bool blew_up = false;
  std::string error;       // the blow-up message
  int interrupted_by = 0;  // the signal that stopped the loop, or 0
  double seconds = 0;      // wall time of the loop, sinks included
  [[nodiscard]] double ms_per_advance() const { return done ? 1e3 * seconds / double(done) : 0.0; }
  [[nodiscard]] std::string status() const { return std::string(status_name(blew_up, interrupted_by)); }
};

enum class Advance { frame, step };

// Calls after(done) once after each completed advance. A SimulationError from `after` (a measure
// that is not finite) is a blow-up too, and that advance is not counted: no sink saw it.
template <class Real, class After>
LoopOutcome run_loop(World<Real>& world, long long count, Advance advance, bool stop_on_signal, After&& after) {
  LoopOutcome o;
  const auto t0 = std::chrono::steady_clock::now();
  for (long long k = 0; k < count; ++k) {
    if (stop_on_signal && stop_requested()) {  // checked between advances: the last one is whole
      o.interrupted_by = stop_requested();
      break;
    }
    try {
      if (advance == Advance::frame)
        world.advance_frame();
      else
        world.step();
      after(o.done + 1);
    } catch (const SimulationError& e) {
      o.blew_up = true;
      o.error = e.what();
      break;
    }
    ++o.done;
  }
  o.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return o;
}

}  // namespace softlab::run
