// softlab sweep: the Cartesian product, one CSV per run identical to a run alone, the summary.
#include "lab/sweep.hpp"
#include "test_util.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

namespace softlab::lab {
namespace {

// The CSV without its timing columns (ms_*), which differ from run to run.
std::string without_timings(const std::string& csv) {
  std::istringstream in(csv);
  std::string line, out;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ls(line);
    for (std::string cell; std::getline(ls, cell, ',');) f.push_back(cell);
    for (std::size_t k = 0; k < f.size(); ++k)
      if (k < 11 || k > 18) out += f[k] + ",";  // columns 11..18 are ms_neighbors .. ms_step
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
  EXPECT_EQ(std::count(summary.begin(), summary.end(), '\n'), 2 + 1 + 6);  // context, header, rows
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
  EXPECT_LT(runs[0].result.measures.max[Measure::enclosed_volume], runs[2].result.measures.max[Measure::enclosed_volume]);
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

TEST(Sweep, EveryCombinationIsValidatedBeforeTheFirstRun) {
  const test::TempDir dir;
  SweepOptions o;
  o.scene = dir.file("tiny.toml", kScene).string();
  o.axes = {parse_axis("alpha=1,2,-3")};
  o.out = dir.path() / "out";
  std::ostringstream log;
  test::expect_input_error([&] { (void)run_sweep(o, log); }, {"alpha", "must be > 0"});
  EXPECT_FALSE(std::filesystem::exists(o.out / "summary.csv"));
  test::expect_input_error([] { (void)parse_axis("alpha=1,,2"); }, {"empty value"});
}

}  // namespace
}  // namespace softlab::lab
