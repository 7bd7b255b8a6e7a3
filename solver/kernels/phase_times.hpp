// SPDX-License-Identifier: MIT
// Wall time per phase of a step (seed Fig. 4-20), accumulated over the steps of a frame. The
// one list of phases: PhaseTimes, the CSV's ms_* columns, the sweep and the bench counters are
// generated from kPhaseNames (as Box2D's b2Profile names its timers once).
#pragma once

#include <array>
#include <chrono>
#include <cstddef>
#include <string_view>

namespace softlab::inline solver {

// gravity has a pass, and a time, of its own only when it cannot join the last force pass (see
// World::forces_into); otherwise its cost is inside the spring or pressure phase.
// collide is the rigid colliders' response and the contacts between bodies; check is the blow-up
// check of every point after the step (finite, below max_speed). When the colliders and the
// check ride in the integration's pass over the points (World::plan_step says when), their cost is
// inside integrate, and collide and check hold only what is left of them. So is the pressure's
// per-point gather when it rides in that pass (a scheme with one such pass, a body without caps):
// pressure then holds its pass over the triangles and the volume. step is the whole
// step, so every pass of it is inside one of the phases before.
enum class Phase { neighbors, spring, sph, pressure, added, gravity, integrate, collide, check, step };
inline constexpr std::size_t kPhaseCount = static_cast<std::size_t>(Phase::step) + 1;  // step is last
inline constexpr std::array<std::string_view, kPhaseCount> kPhaseNames{
    "neighbors", "spring", "sph", "pressure", "added", "gravity", "integrate", "collide", "check", "step"};

struct PhaseTimes {
  std::array<double, kPhaseCount> seconds{};

  double& operator[](Phase p) { return seconds[static_cast<std::size_t>(p)]; }
  double operator[](Phase p) const { return seconds[static_cast<std::size_t>(p)]; }
  PhaseTimes& operator+=(const PhaseTimes& o) {
    for (std::size_t k = 0; k < kPhaseCount; ++k) seconds[k] += o.seconds[k];
    return *this;
  }
  // The force phases (neighbours, springs, SPH, pressure, an added term, gravity), summed.
  [[nodiscard]] double forces() const {
    const auto& s = seconds;
    return s[0] + s[1] + s[2] + s[3] + s[4] + s[5];
  }
};

// Adds the wall time of its scope to one phase.
class ScopedTimer {
 public:
  ScopedTimer(PhaseTimes& times, Phase phase) : into_(times[phase]), start_(std::chrono::steady_clock::now()) {}
  ~ScopedTimer() { into_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count(); }
  ScopedTimer(const ScopedTimer&) = delete;
  ScopedTimer& operator=(const ScopedTimer&) = delete;

 private:
  double& into_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace softlab::solver
