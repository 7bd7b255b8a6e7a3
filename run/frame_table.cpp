// SPDX-License-Identifier: MIT
#include "run/frame_table.hpp"

#include "core/errors.hpp"
#include "core/format.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace softlab::inline run {

namespace {

std::string cell(Format f, double v) {
  switch (f) {
    case Format::g9:
      return csv_number(v, 9);
    case Format::g6:
      return csv_number(v, 6);
    case Format::count:
      return csv_fixed(v, 0);  // an exact integer below 2^53
  }
  return csv_number(v, 9);
}

}  // namespace

void require_finite(const FrameStats& s, long long frame) {
  for (std::size_t m = 0; m < kMeasureCount; ++m)
    if (!std::isfinite(s.values[m]))
      throw SimulationError("frame " + std::to_string(frame) + ": the measure " + std::string(kMeasures[m].name) +
                            " is " + (std::isnan(s.values[m]) ? "NaN" : "infinite") +
                            " (the state overflowed: reduce dt or the stiffness, or check the scene's scales)");
}

std::string frame_csv_header() {
  std::string h = "frame";
  for (std::size_t m = 0; m < kMeasureCount; ++m) {
    h += ",";
    h += kMeasures[m].name;
    if (m == static_cast<std::size_t>(kPhasesAfter))
      for (std::string_view p : kPhaseNames) h += ",ms_" + std::string(p);
  }
  return h;
}

std::string frame_csv_row(long long frame, const FrameStats& s, const PhaseTimes& t) {
  std::string row = std::to_string(frame);
  for (std::size_t m = 0; m < kMeasureCount; ++m) {
    row.append(",").append(cell(kMeasures[m].format, s.values[m]));
    if (m == static_cast<std::size_t>(kPhasesAfter))
      for (double seconds : t.seconds) row.append(",").append(csv_fixed(1e3 * seconds, 4));
  }
  return row;
}

void MeasureTrack::add(const FrameStats& s) {
  if (empty) start = min = max = s;
  empty = false;
  end = s;
  for (std::size_t m = 0; m < kMeasureCount; ++m) {
    min.values[m] = std::min(min.values[m], s.values[m]);
    max.values[m] = std::max(max.values[m], s.values[m]);
  }
}

std::string summary_header() {
  std::string h;
  for (const SummaryColumn& c : kSummaryColumns) h.append(h.empty() ? "" : ",").append(c.name);
  return h;
}

std::string summary_fields(const MeasureTrack& track, double rest_volume) {
  const double v0 = rest_volume > 0 ? rest_volume : std::nan("");
  std::string row;
  for (const SummaryColumn& c : kSummaryColumns) {
    const FrameStats& s = c.of == Of::start ? track.start
                          : c.of == Of::end ? track.end
                          : c.of == Of::min ? track.min
                                            : track.max;
    double v = s[c.measure];
    if (c.per_rest_volume) v /= v0;
    if (!row.empty()) row.push_back(',');
    char buf[40];
    if (kMeasures[static_cast<std::size_t>(c.measure)].format == Format::count)
      std::snprintf(buf, sizeof buf, "%.0f", v);
    else if (std::isfinite(v))
      std::snprintf(buf, sizeof buf, "%.6g", v);
    else
      buf[0] = '\0';  // never "nan" in a CSV
    row += buf;
  }
  return row;
}

}  // namespace softlab::run
