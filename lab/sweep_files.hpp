// SPDX-License-Identifier: MIT
// A sweep's folder read back: which runs a killed sweep completed (--resume), and shard folders
// joined into the summary an unsharded sweep writes (--merge).
//
// A run is complete when its summary row is whole (written after the run's CSV and summary JSON
// were closed), its status is not `interrupted`, its CSV holds frames_done + 1 rows ending in a
// newline and its summary JSON is whole. Anything less is redone, never trusted.
#pragma once

#include "core/files.hpp"

#include <cstddef>
#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

namespace softlab::lab {

struct SummaryRow {
  std::size_t run = 0;
  std::string text;  // the row verbatim
};

struct SummaryFile {
  std::vector<std::string> context;  // the "# key: value" lines, verbatim
  std::string header;
  std::vector<SummaryRow> rows;  // whole rows only: a half-written last line is dropped
};

// Throws InputError naming the file when it is not a sweep summary.
[[nodiscard]] SummaryFile read_summary(const std::filesystem::path& file);
// The same from the file's text (`file` names it in messages; the fuzzer's entry).
[[nodiscard]] SummaryFile parse_summary(std::string_view text, const std::filesystem::path& file);

// Empty when `s` is of the sweep with this header and these # lines; else what differs first
// ("its line '# frames: 30' is '# frames: 60' here").
[[nodiscard]] std::string sweep_difference(const SummaryFile& s, const std::string& header,
                                           const std::vector<std::string>& context);

// The fields of one CSV row ("quoted, fields" as the writer quotes them).
[[nodiscard]] std::vector<std::string> csv_fields(const std::string& row);

// summary.csv, or summary.shard-I-of-N.csv for shard I of N (N > 1).
[[nodiscard]] std::string summary_name(std::size_t shard, std::size_t shards);

// Whether the summary row `row` (under `header`) is of a run whose files in `dir` are all
// complete (read without following links). `why` says what is missing when it is not.
[[nodiscard]] bool run_complete(const std::string& header, const std::string& row, const files::Folder& dir,
                                std::string& why);

// Joins the summaries of `dirs` (shard folders, or one folder holding every shard's summary)
// into OUT/summary.csv, rows in run order; copies each run's files into OUT when it is another
// folder. Throws InputError when the summaries are of different sweeps, a run is missing, or a
// row names a run the sweep does not have. OUT is locked as a sweep locks it. Returns the
// number of runs.
std::size_t merge_sweeps(const std::vector<std::filesystem::path>& dirs, const std::filesystem::path& out,
                         std::ostream& log);

}  // namespace softlab::lab
