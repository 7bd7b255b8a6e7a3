// SPDX-License-Identifier: MIT
// `softlab sweep`: one scene run over the Cartesian product of parameter values, several runs at
// once, one CSV per run plus a summary CSV with one row per run.
//
// Runs are independent: each gets a one-thread TBB arena, and `jobs` of them run side by side
// (the solver's loops give the same bits for any thread count, so a run's CSV is the same as
// when it runs alone). Every combination is validated before the first run starts. A run that
// blows up keeps its rows and gets status blew_up; SIGINT/SIGTERM finish each running frame,
// and the summary keeps every run that ended, with interrupted ones marked so.
//
// For many machines (docs/usage.md "Sweeps on many machines"): `shard`/`shards` run every N-th run
// from I (a scheduler's job array; summary.shard-I-of-N.csv), lab/sweep_files.hpp merges the
// shard folders, and `resume` keeps every complete run of a killed sweep and redoes the rest.
#pragma once

#include "run/runner.hpp"
#include "solver/scene/scene.hpp"

#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

namespace softlab::lab {

// One --set: a key and the values it takes ("alpha=0.25,1,3,4").
struct SweepAxis {
  std::string key;
  std::vector<std::string> values;
};
[[nodiscard]] SweepAxis parse_axis(std::string_view text);  // throws InputError

struct SweepOptions {
  std::string scene;
  std::vector<SweepAxis> axes;
  std::vector<Override> fixed;  // applied to every run before the axes
  std::filesystem::path out = "results/sweep";
  int jobs = 0;  // runs at once; 0: one per core
  // What each run is given, as `softlab run` takes it (frames, precision, mesh frames: frames_dir
  // then holds a folder per run); the sweep sets each run's files, threads and signals itself.
  RunOptions run;
  std::size_t shard = 0, shards = 1;  // run only runs k with k % shards == shard
  bool resume = false;                // keep the complete runs already in `out`
  bool force_budget = false;          // each run's force budget (STEM.budget.csv) and its shares in the summary
};

// "I/N" with 0 <= I < N; throws InputError naming the option.
void parse_shard(std::string_view text, SweepOptions& o);

struct SweepRun {
  std::size_t index = 0;
  std::vector<Override> assignment;  // one per axis
  std::string label;                 // "alpha=0.25 beta=1"
  std::filesystem::path csv;
  double rest_volume = 0;  // of the scene's bodies at rest
  RunResult result;
  bool kept = false;  // complete from an earlier, killed sweep (resume)
};

// Runs the sweep (this shard's runs); writes OUT/<run>.csv, OUT/<run>.summary.json and
// OUT/summary.csv (summary.shard-I-of-N.csv for a shard). Returns this shard's runs.
std::vector<SweepRun> run_sweep(const SweepOptions& o, std::ostream& log);

// The summary CSV's header (its columns after the run index and one column per axis key).
[[nodiscard]] std::string sweep_summary_columns(bool force_budget = false);

}  // namespace softlab::lab
