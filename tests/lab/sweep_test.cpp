// SPDX-License-Identifier: MIT
// softlab sweep: the Cartesian product, one CSV per run identical to a run alone, the summary.
#include "lab/sweep.hpp"
#include "lab/sweep_files.hpp"
#include "test_util.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace softlab::lab {
namespace {

// The CSV without its timing columns (those the header names ms_*), which differ from run to run.
std::string without_timings(const std::string& csv) {
  std::istringstream in(csv);
  std::string line, out;
  std::vector<bool> timing;  // per column, from the header line
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ls(line);
    for (std::string cell; std::getline(ls, cell, ',');) f.push_back(cell);
    if (timing.empty())
      for (const std::string& name : f) timing.push_back(name.starts_with("ms_"));
    for (std::size_t k = 0; k < f.size(); ++k)
      if (k >= timing.size() || !timing[k]) out += f[k] + ",";
    out += "\n";
  }
  return out;
}

const char* kScene = R"(
name = "tiny"
[simulation]
dt = 0.001
frames = 40
backend = "grid"
[[body]]
mesh = { generator = "icosphere", subdivisions = 2, radius = 0.2 }
translate = [0, 0.3, 0]
weights = { alpha = 1.0, beta = 1.0, gamma = 1.0, delta = 1.0 }
spring = { ks = 50.0, kd = 0.05 }
sph = { h = 0.08, k = 0.05 }
pressure = { N = 1.0 }
[[collider]]
type = "plane"
)";

TEST(Sweep, RunsTheProductAndEachRunMatchesARunAlone) {
  const test::TempDir dir;
  const auto scene_file = dir.file("tiny.toml", kScene);
  SweepOptions o;
  o.scene = scene_file.string();
  o.axes = {parse_axis("alpha=0.5,2"), parse_axis("gamma=0,1,3")};
  o.out = dir.path() / "out";
  o.jobs = 2;
  std::ostringstream log;
  const auto runs = run_sweep(o, log);
  ASSERT_EQ(runs.size(), 6u);
  const std::string summary = test::read_text(o.out / "summary.csv");
  EXPECT_NE(summary.find("run,alpha,gamma,status,frames_done"), std::string::npos) << summary;
  EXPECT_EQ(std::count(summary.begin(), summary.end(), '\n'), 8 + 1 + 6);  // context, header, rows
  EXPECT_NE(log.str().find("sweep: 6/6 done"), std::string::npos) << log.str();
  for (const SweepRun& r : runs) {
    EXPECT_EQ(run_status(r.result), "completed") << r.label;
    // The same scene run alone, on all cores, gives the same rows (timings aside).
    RunOptions alone;
    alone.csv = dir.path() / ("alone_" + std::to_string(r.index) + ".csv");
    alone.progress = false;
    alone.stop_on_signal = false;
    std::ostringstream quiet;
    const RunResult a = run_scene(load_scene(o.scene, r.assignment), alone, quiet);
    EXPECT_EQ(a.state_hash, r.result.state_hash) << r.label;
    EXPECT_EQ(without_timings(test::read_text(alone.csv)), without_timings(test::read_text(r.csv))) << r.label;
  }
  // More gas, more volume: the summary's measures follow the parameters.
  EXPECT_LT(runs[0].result.measures.max[Measure::enclosed_volume],
            runs[2].result.measures.max[Measure::enclosed_volume]);
}

TEST(Sweep, ABlownUpRunKeepsItsRowsAndTheOthersFinish) {
  const test::TempDir dir;
  SweepOptions o;
  o.scene = dir.file("tiny.toml", kScene).string();
  o.axes = {parse_axis("ks=50,1e9")};
  o.out = dir.path() / "out";
  std::ostringstream log;
  const auto runs = run_sweep(o, log);
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(run_status(runs[0].result), "completed");
  EXPECT_EQ(run_status(runs[1].result), "blew_up");
  const std::string csv = test::read_text(runs[1].csv);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 2 + runs[1].result.frames_done);
  EXPECT_NE(test::read_text(o.out / "summary.csv").find("blew_up"), std::string::npos);
}

// --force-budget: each run's budget file, each term's share in the summary (zero exactly where
// its weight is), the same trajectory as without, and the closing per-term summary.
TEST(Sweep, AForceBudgetSweepGivesEachRunsSharesAndAClosingSummary) {
  const test::TempDir dir;
  SweepOptions o;
  o.scene = dir.file("tiny.toml", kScene).string();
  o.axes = {parse_axis("beta=0,1")};
  o.out = dir.path() / "out";
  o.force_budget = true;
  std::ostringstream log;
  const auto runs = run_sweep(o, log);
  ASSERT_EQ(runs.size(), 2u);
  std::ifstream in(o.out / "summary.csv");
  std::string line;
  std::vector<std::vector<std::string>> rows;
  while (std::getline(in, line))
    if (!line.empty() && line[0] != '#') rows.push_back(csv_fields(line));
  ASSERT_EQ(rows.size(), 3u);
  const auto col = [&](const std::string& name) {
    const auto at = std::find(rows[0].begin(), rows[0].end(), name);
    EXPECT_NE(at, rows[0].end()) << name;
    return std::size_t(at - rows[0].begin());
  };
  // The summary lists runs as they end, which two threads may swap: find each by its β.
  const auto row_of = [&](const std::string& beta) {
    for (std::size_t r = 1; r < rows.size(); ++r)
      if (rows[r][col("beta")] == beta) return r;
    ADD_FAILURE() << "no run with beta = " << beta;
    return std::size_t{1};
  };
  EXPECT_EQ(std::stod(rows[row_of("0")][col("share_fluid")]), 0.0) << "beta = 0";
  EXPECT_GT(std::stod(rows[row_of("1")][col("share_fluid")]), 0.0) << "beta = 1";
  for (std::size_t r : {1u, 2u}) {
    double total = 0;
    for (const char* t : {"body", "fluid", "volume", "gravity", "collision"})
      total += std::stod(rows[r][col(std::string("share_") + t)]);
    EXPECT_NEAR(total, 1.0, 1e-5) << "shares of the summed RMS (6 digits each)";
    EXPECT_GT(std::stod(rows[r][col("term_ms_body")]), 0.0);
  }
  for (const SweepRun& r : runs) {
    const std::string budget = test::read_text(o.out / (r.csv.stem().string() + ".budget.csv"));
    EXPECT_NE(budget.find("frame,time,body,term,weight,rms,max"), std::string::npos) << r.label;
    std::ostringstream quiet;
    RunOptions plain;
    plain.progress = plain.stop_on_signal = false;
    EXPECT_EQ(run_scene(load_scene(o.scene, r.assignment), plain, quiet).state_hash, r.result.state_hash) << r.label;
  }
  EXPECT_NE(log.str().find("sweep: force budget over 2 run(s)"), std::string::npos) << log.str();
  EXPECT_NE(log.str().find("fluid"), std::string::npos) << log.str();
}

TEST(Sweep, EveryCombinationIsValidatedBeforeTheFirstRun) {
  const test::TempDir dir;
  SweepOptions o;
  o.scene = dir.file("tiny.toml", kScene).string();
  o.axes = {parse_axis("alpha=1,2,-3")};
  o.out = dir.path() / "out";
  std::ostringstream log;
  test::expect_input_error([&] { (void)run_sweep(o, log); }, {"alpha", "must be > 0"});
  EXPECT_FALSE(std::filesystem::exists(o.out / "summary.csv"));
  test::expect_usage_error([] { (void)parse_axis("alpha=1,,2"); }, {"empty value"});
  // Arrays sweep too: the list is split at the commas outside brackets.
  const SweepAxis g = parse_axis("gravity=[0,-5,0],[0, -9.81, 0]");
  EXPECT_EQ(g.values, (std::vector<std::string>{"[0,-5,0]", "[0, -9.81, 0]"}));
  test::expect_usage_error([] { (void)parse_axis("gravity=[0,-5,0"); }, {"without its ']'"});
}

// A summary's rows by run, each without its wall_seconds field; and the header.
std::map<std::size_t, std::string> rows_of(const std::filesystem::path& file) {
  const SummaryFile s = read_summary(file);
  const auto h = csv_fields(s.header);
  const auto wall = static_cast<std::size_t>(std::find(h.begin(), h.end(), "wall_seconds") - h.begin());
  std::map<std::size_t, std::string> out;
  for (const SummaryRow& r : s.rows) {
    auto f = csv_fields(r.text);
    f.erase(f.begin() + static_cast<std::ptrdiff_t>(wall));
    std::string row;
    for (const auto& x : f) row += x + "|";
    out[r.run] = row;
  }
  return out;
}

SweepOptions six_runs(const test::TempDir& dir, const std::string& out) {
  SweepOptions o;
  o.scene = dir.file("tiny.toml", kScene).string();
  o.axes = {parse_axis("alpha=0.5,2"), parse_axis("gamma=0,1,3")};
  o.out = dir.path() / out;
  o.jobs = 2;
  o.run.frames = 15;
  return o;
}

// Every run's CSV in `a` equals the one in `b`, timings aside.
void expect_same_runs(const std::filesystem::path& a, const std::filesystem::path& b) {
  const auto rows = rows_of(a / "summary.csv");
  ASSERT_EQ(rows, rows_of(b / "summary.csv"));
  int runs = 0;
  for (const auto& e : std::filesystem::directory_iterator(a)) {
    if (e.path().extension() != ".csv" || e.path().filename() == "summary.csv") continue;
    ++runs;
    EXPECT_EQ(without_timings(test::read_text(e.path())), without_timings(test::read_text(b / e.path().filename())))
        << e.path().filename();
  }
  EXPECT_EQ(runs, static_cast<int>(rows.size()));
}

TEST(Sweep, ThreeShardsMergedEqualTheUnshardedSweep) {
  const test::TempDir dir;
  std::ostringstream log;
  (void)run_sweep(six_runs(dir, "whole"), log);
  std::vector<std::filesystem::path> shards;
  for (std::size_t i = 0; i < 3; ++i) {
    SweepOptions o = six_runs(dir, "shard" + std::to_string(i));
    parse_shard(std::to_string(i) + "/3", o);
    const auto runs = run_sweep(o, log);
    ASSERT_EQ(runs.size(), 2u);
    EXPECT_EQ(runs[0].index, i);  // every third run from run i, in the sweep's order
    EXPECT_EQ(runs[1].index, i + 3);
    EXPECT_TRUE(std::filesystem::exists(o.out / ("summary.shard-" + std::to_string(i) + "-of-3.csv")));
    shards.push_back(o.out);
  }
  // Two shards are not the sweep: the merge names the runs it lacks.
  test::expect_input_error(
      [&] {
        (void)merge_sweeps({shards[0], shards[2]}, dir.path() / "part", log);
      },
      {"run(s) 1, 4 of 6 are missing", "--resume"});
  EXPECT_EQ(merge_sweeps(shards, dir.path() / "merged", log), 6u);
  expect_same_runs(dir.path() / "whole", dir.path() / "merged");
  // The # lines too (the shard line dropped), so a merged sweep resumes like an unsharded one.
  const SummaryFile whole = read_summary(dir.path() / "whole" / "summary.csv");
  EXPECT_EQ(read_summary(dir.path() / "merged" / "summary.csv").context, whole.context);
  // Shards of another sweep do not merge with these.
  SweepOptions other = six_runs(dir, "other");
  other.axes[0] = parse_axis("alpha=0.5,3");
  parse_shard("1/3", other);
  (void)run_sweep(other, log);
  test::expect_input_error(
      [&] {
        (void)merge_sweeps({shards[0], other.out, shards[2]}, dir.path() / "mix", log);
      },
      {"is of another sweep"});
}

TEST(Sweep, AResumedSweepRedoesExactlyTheRunsAKillLeftIncomplete) {
  const test::TempDir dir;
  std::ostringstream log;
  (void)run_sweep(six_runs(dir, "whole"), log);
  SweepOptions o = six_runs(dir, "killed");
  const auto first = run_sweep(o, log);
  // What a SIGKILL mid-sweep leaves: run 1's CSV cut mid-row, run 2's summary row never written,
  // run 3's row cut off as the last line, run 4 stopped by Ctrl-C (status interrupted).
  const std::string csv1 = test::read_text(first[1].csv);
  std::ofstream(first[1].csv, std::ios::trunc) << csv1.substr(0, csv1.size() - 7);
  const std::filesystem::path summary = o.out / "summary.csv";
  std::string text = test::read_text(summary), kept;
  std::istringstream in(text);
  std::string cut_row;
  for (std::string line; std::getline(in, line);) {
    const bool row = !line.empty() && std::isdigit(static_cast<unsigned char>(line[0]));
    const std::size_t run = row ? std::stoul(line) : 99;
    if (run == 2) continue;
    if (run == 3) {
      cut_row = line.substr(0, line.size() / 2);
      continue;
    }
    if (run == 4) line.replace(line.find("completed"), 9, "interrupted");
    kept += line + "\n";
  }
  std::ofstream(summary, std::ios::trunc) << kept << cut_row;
  o.resume = true;
  std::ostringstream resumed;
  const auto runs = run_sweep(o, resumed);
  ASSERT_EQ(runs.size(), 6u);
  std::vector<std::size_t> redone;
  for (const SweepRun& r : runs)
    if (!r.kept) redone.push_back(r.index);
  EXPECT_EQ(redone, (std::vector<std::size_t>{1, 2, 3, 4})) << resumed.str();
  EXPECT_NE(resumed.str().find("run 1 is redone: " + first[1].csv.filename().string() + " ends mid-row"),
            std::string::npos)
      << resumed.str();
  EXPECT_NE(resumed.str().find("run 4 is redone: it was interrupted"), std::string::npos) << resumed.str();
  EXPECT_NE(resumed.str().find("4 run(s) to do, 2 kept"), std::string::npos) << resumed.str();
  expect_same_runs(dir.path() / "whole", o.out);
  // A resume of another sweep into this folder is refused before any run.
  SweepOptions other = six_runs(dir, "killed");
  other.axes[1] = parse_axis("gamma=0,2,3");
  other.resume = true;
  test::expect_input_error([&] { (void)run_sweep(other, resumed); }, {"is of another sweep", "--out"});
  expect_same_runs(dir.path() / "whole", o.out);
}

TEST(Sweep, AShardIsIOfNWithIBelowN) {
  SweepOptions o;
  for (const char* bad : {"3/3", "1", "a/2", "1/0", "-1/2", "1/2/3", ""})
    test::expect_usage_error([&] { parse_shard(bad, o); }, {"--shard", "expected I/N"});
  parse_shard("2/5", o);
  EXPECT_EQ(o.shard, 2u);
  EXPECT_EQ(o.shards, 5u);
}

}  // namespace
}  // namespace softlab::lab
