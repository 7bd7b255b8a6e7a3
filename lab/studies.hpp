// SPDX-License-Identifier: MIT
// The accuracy lab (`softlab accuracy`): what speed costs in accuracy and where each integrator
// stays stable. Each study writes one or two CSV files into `out` (rows flushed as they are
// measured, `# key: value` context lines first) and a short table to `log`.
//
//   error      error against a reference (RK4 at a step 64× below the smallest tried) and cost
//              per step, per integrator and step, on three cases        → error_<case>.csv
//   stability  largest stable step against spring stiffness 10 … 10⁹ (bisection on the step,
//              the blow-up detector as the judge), per integrator       → stability.csv
//   drift      energy and volume of an undamped closed body over 100,000 steps
//                                                                       → drift.csv, drift_series.csv
//   precision  float against double: error and speed on the same cases  → precision.csv
//   variants   the seed's model variants against the consistent ones, each as the measured
//              difference in the quantity it affects                    → variants.csv
#pragma once

#include "run/csv.hpp"

#include <filesystem>
#include <iosfwd>
#include <span>
#include <string_view>

namespace softlab::lab {

struct StudyOptions {
  std::filesystem::path out = "softlab-accuracy";
  bool quick = false;  // minutes → seconds: fewer steps, cases and stiffnesses (the test suite)
};

void error_study(const StudyOptions& o, std::ostream& log);
void stability_study(const StudyOptions& o, std::ostream& log);
void drift_study(const StudyOptions& o, std::ostream& log);
void precision_study(const StudyOptions& o, std::ostream& log);
void variants_study(const StudyOptions& o, std::ostream& log);

// The studies, in the order `all` runs them: {name, function, one-line doc}. Adding a study is
// its file and one line of this table (lab/studies.cpp).
struct StudyInfo {
  std::string_view name;
  void (*run)(const StudyOptions&, std::ostream&);
  std::string_view doc;
};
[[nodiscard]] std::span<const StudyInfo> studies();
// The study called `name`; throws InputError naming the known ones (and `all`) otherwise.
[[nodiscard]] const StudyInfo& find_study(std::string_view name);

// Runs `chosen` in order in one process; under `mpirun -np P` the studies are spread over the
// ranks (the next study to the first free rank), each remote study's CSV files are sent to rank
// 0 and written into `o.out` when it ends, and rank 0 prints every study's table. Ranks other
// than 0 print nothing. Returns this rank's number.
int run_studies(std::span<const StudyInfo* const> chosen, const StudyOptions& o, std::ostream& log);

// A study's CSV file, a name of its own in the study's --out folder: its first context line
// names the study.
inline CsvFile study_csv(const std::filesystem::path& path, std::string_view study, std::string_view header,
                         CsvFile::Context context = {}) {
  context.insert(context.begin(), {"study", std::string(study)});
  return CsvFile(files::Output::in(files::Folder::user(path.parent_path()), path.filename().string()), header, context);
}

}  // namespace softlab::lab
