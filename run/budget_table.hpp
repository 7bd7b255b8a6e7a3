// SPDX-License-Identifier: MIT
// A run's force budget as a CSV (--force-budget FILE) and its closing summary.
//
// One row per measured frame, body and term of solver/world/force_budget.hpp:
//   frame,time,body,term,weight,rms,max,net_x,net_y,net_z
// (forces in N; rms and max over the body's points). Frame 0 is the initial state, whose
// collision term is zero. The summary gives each term's mean share of the terms' summed RMS
// (every body's points pooled), its mean RMS and largest magnitude, and the wall time per frame
// of the phases that compute it; it names the terms under 1 % and what skipping them saves.
#pragma once

#include "run/csv.hpp"
#include "solver/world/force_budget.hpp"

#include <array>
#include <filesystem>
#include <string>

namespace softlab::inline run {

class BudgetTable {
 public:
  explicit BudgetTable(const files::Output& file);
  // The rows of one frame; `times`: the frame's phase times (not counted for frame 0).
  template <class Real>
  void add(const World<Real>& world, const ForceBudget<Real>& budget, long long frame, const PhaseTimes& times);
  void close() { csv_.close(); }
  [[nodiscard]] std::string summary() const;
  // Each term's mean share of the summed RMS over the frames, and the ms per frame of its phases.
  [[nodiscard]] std::array<double, kForceTermCount> shares() const;
  [[nodiscard]] std::array<double, kForceTermCount> ms_per_frame() const;

 private:
  CsvFile csv_;
  long long frames_ = 0, timed_frames_ = 0;
  std::array<double, kForceTermCount> share_{}, rms_{}, max_{}, seconds_{};
  double step_seconds_ = 0;
  std::array<std::string, kForceTermCount> weight_;  // the weight of body 0, or "mixed"
};

}  // namespace softlab::run
