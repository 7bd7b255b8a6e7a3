// SPDX-License-Identifier: MIT
#include "run/budget_table.hpp"

#include "core/format.hpp"

#include <cmath>
#include <cstdio>

namespace softlab::inline run {

BudgetTable::BudgetTable(const files::Output& file)
    : csv_(file, "frame,time,body,term,weight,rms,max,net_x,net_y,net_z") {}

template <class Real>
void BudgetTable::add(const World<Real>& world, const ForceBudget<Real>& budget, long long frame,
                      const PhaseTimes& times) {
  std::array<double, kForceTermCount> sum2{}, max{};
  double points = 0;
  for (std::size_t b = 0; b < budget.bodies(); ++b) {
    const BodySpec& spec = world.bodies()[b].spec();
    const double n = double(world.bodies()[b].size());
    points += n;
    for (std::size_t t = 0; t < kForceTermCount; ++t) {
      const TermStats& s = budget.stats(b, t);
      const std::string w = csv_number(term_weight(spec, t), 9);
      std::string row = std::to_string(frame);
      row.append(",").append(csv_number(world.time(), 9)).append(",").append(std::to_string(b)).append(",");
      row.append(kForceTerms[t].name).append(",").append(w);
      for (double v : {s.rms, s.max, s.net.x(), s.net.y(), s.net.z()}) row.append(",").append(csv_number(v, 9));
      csv_.row(row);
      sum2[t] += s.rms * s.rms * n;
      max[t] = std::max(max[t], s.max);
      if (frames_ == 0 && b == 0)
        weight_[t] = w;
      else if (weight_[t] != w)
        weight_[t] = "mixed";
    }
  }
  double total = 0;
  std::array<double, kForceTermCount> rms{};
  for (std::size_t t = 0; t < kForceTermCount; ++t) total += rms[t] = points > 0 ? std::sqrt(sum2[t] / points) : 0.0;
  for (std::size_t t = 0; t < kForceTermCount; ++t) {
    share_[t] += total > 0 ? rms[t] / total : 0.0;
    rms_[t] += rms[t];
    max_[t] = std::max(max_[t], max[t]);
    if (frame > 0) seconds_[t] += term_seconds(times, t);
  }
  if (frame > 0) step_seconds_ += times[Phase::step], ++timed_frames_;
  ++frames_;
}

std::array<double, kForceTermCount> BudgetTable::shares() const {
  std::array<double, kForceTermCount> out{};
  for (std::size_t t = 0; t < kForceTermCount; ++t) out[t] = frames_ ? share_[t] / double(frames_) : 0.0;
  return out;
}

std::array<double, kForceTermCount> BudgetTable::ms_per_frame() const {
  std::array<double, kForceTermCount> out{};
  for (std::size_t t = 0; t < kForceTermCount; ++t)
    out[t] = timed_frames_ ? 1e3 * seconds_[t] / double(timed_frames_) : 0.0;
  return out;
}

std::string BudgetTable::summary() const {
  if (frames_ == 0) return {};
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "force budget over %lld frame(s) (RMS over every point; share of the terms' summed RMS):\n"
                "  %-10s %8s %8s %12s %12s %10s\n",
                frames_, "term", "weight", "share", "mean RMS N", "max N", "ms/frame");
  std::string out = buf;
  const double per_frame = timed_frames_ ? 1e3 / double(timed_frames_) : 0.0;
  std::string small;
  for (std::size_t t = 0; t < kForceTermCount; ++t) {
    const double share = share_[t] / double(frames_);
    std::snprintf(buf, sizeof buf, "  %-10s %8s %7.2f%% %12.4g %12.4g %10.3f\n",
                  std::string(kForceTerms[t].name).c_str(), weight_[t].c_str(), 100 * share, rms_[t] / double(frames_),
                  max_[t], seconds_[t] * per_frame);
    out += buf;
    if (share < 0.01 && weight_[t] != "0" && t != term_index("collision")) {
      std::snprintf(buf, sizeof buf, "%s%s (%.2f%%): skipping it would save %.3f of %.3f ms/frame",
                    small.empty() ? "" : "; ", std::string(kForceTerms[t].name).c_str(), 100 * share,
                    seconds_[t] * per_frame, step_seconds_ * per_frame);
      small += buf;
    }
  }
  if (!small.empty()) out += "  under 1 %: " + small + "\n";
  return out;
}

template void BudgetTable::add(const World<float>&, const ForceBudget<float>&, long long, const PhaseTimes&);
template void BudgetTable::add(const World<double>&, const ForceBudget<double>&, long long, const PhaseTimes&);

}  // namespace softlab::run
