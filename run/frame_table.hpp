// SPDX-License-Identifier: MIT
// A run's per-frame CSV and its summary, generated from the one list of measures
// (solver/measures/frame_stats.hpp) and the one list of phases (solver/kernels/phase_times.hpp).
#pragma once

#include "solver/kernels/phase_times.hpp"
#include "solver/measures/frame_stats.hpp"

#include <array>
#include <string>
#include <string_view>

namespace softlab::inline run {

// frame, the measures up to `contacts`, ms_<phase> for every phase, the remaining measures.
// (The phase columns stand where the first version of the file put them; measures added
// since are appended after them, so older CSVs keep their column order.)
inline constexpr Measure kPhasesAfter = Measure::contacts;

[[nodiscard]] std::string frame_csv_header();
// Every measure of a frame is a number, so a CSV cell is never empty for want of one: the first
// that is not throws a SimulationError naming the frame and the measure (a blow-up, exit 3).
void require_finite(const FrameStats& s, long long frame);
[[nodiscard]] std::string frame_csv_row(long long frame, const FrameStats& s, const PhaseTimes& t);

// What a run's frames add up to: each measure's first, last, smallest and largest value.
struct MeasureTrack {
  FrameStats start, end, min, max;
  void add(const FrameStats& s);  // the first call sets all four
  bool empty = true;
};

// The measure columns of a run's summary row (a sweep's summary.csv): one measure each, at
// the run's start or end or its smallest or largest, volumes relative to the rest volume.
enum class Of { start, end, min, max };
struct SummaryColumn {
  std::string_view name;
  Measure measure;
  Of of;
  bool per_rest_volume = false;
};
inline constexpr std::array<SummaryColumn, 18> kSummaryColumns{{
    {"volume_end_rel", Measure::enclosed_volume, Of::end, true},
    {"volume_min_rel", Measure::enclosed_volume, Of::min, true},
    {"volume_max_rel", Measure::enclosed_volume, Of::max, true},
    {"roughness_start", Measure::roughness, Of::start},
    {"roughness_end", Measure::roughness, Of::end},
    {"roughness_max", Measure::roughness, Of::max},
    {"shape_change_end", Measure::shape_change, Of::end},
    {"shape_change_max", Measure::shape_change, Of::max},
    {"undulation_end", Measure::undulation, Of::end},
    {"undulation_max", Measure::undulation, Of::max},
    {"wavelength_end", Measure::wavelength, Of::end},
    {"inside_walls_end", Measure::inside_walls, Of::end},
    {"inside_walls_max", Measure::inside_walls, Of::max},
    {"leaked_end", Measure::leaked, Of::end},
    {"leaked_max", Measure::leaked, Of::max},
    {"lowest_end", Measure::lowest_y, Of::end},
    {"com_y_end", Measure::com_y, Of::end},
    {"kinetic_end", Measure::kinetic_energy, Of::end},
}};

// "volume_end_rel,...,kinetic_end" and one row of it: %.6g (empty when not finite), counts whole.
[[nodiscard]] std::string summary_header();
[[nodiscard]] std::string summary_fields(const MeasureTrack& track, double rest_volume);

}  // namespace softlab::run
