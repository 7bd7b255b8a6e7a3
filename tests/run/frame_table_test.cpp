// SPDX-License-Identifier: MIT
// A frame's measures are numbers or the run stops: no CSV cell is ever empty for want of one.
#include "run/frame_table.hpp"
#include "core/errors.hpp"
#include "run/run_loop.hpp"
#include "run/runner.hpp"
#include "solver/scene/library.hpp"
#include "test_util.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <sstream>
#include <string>

namespace softlab {
namespace {

TEST(FrameTable, AMeasureThatIsNotANumberStopsTheRunNamingIt) {
  FrameStats s;
  EXPECT_NO_THROW(require_finite(s, 3));
  s[Measure::kinetic_energy] = std::numeric_limits<double>::infinity();
  try {
    require_finite(s, 7);
    FAIL() << "an infinite kinetic energy passed";
  } catch (const SimulationError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("frame 7: the measure kinetic_energy is infinite", 0), 0u) << e.what();
  }
  s[Measure::kinetic_energy] = 0;
  s[Measure::undulation] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(require_finite(s, 1), SimulationError);
}

// The loop counts a frame whose measures failed as not done: no sink saw it.
TEST(RunLoop, AFrameWhoseMeasuresFailIsABlowUpAndNotCounted) {
  World<double> w(one_body_scene("t", blob_body({})));
  int seen = 0;
  const LoopOutcome o = run_loop(w, 10, Advance::step, false, [&](long long done) {
    if (done == 4) throw SimulationError("frame 4: the measure com_y is NaN");
    ++seen;
  });
  EXPECT_TRUE(o.blew_up);
  EXPECT_EQ(o.done, 3);
  EXPECT_EQ(seen, 3);
  EXPECT_EQ(o.error, "frame 4: the measure com_y is NaN");
}

}  // namespace
}  // namespace softlab

namespace softlab {
namespace {

// The summary carries each body's mesh report: a program reads what the run log prints.
TEST(RunSummary, HoldsEachBodysMeshReport) {
  const test::TempDir dir;
  RunOptions o;
  o.frames = 1;
  o.progress = false;
  o.summary = dir.path() / "summary.json";
  std::ostringstream log;
  const RunResult r = run_scene(load_scene("default"), o, log);
  ASSERT_EQ(r.meshes.size(), 1u);
  EXPECT_EQ(r.meshes[0].second.points, 1986u);
  EXPECT_NE(log.str().find("1986 points, 5952 edges, 3968 triangles"), std::string::npos) << log.str();
  const std::string json = test::read_text(o.summary);
  for (const char* part : {"\"meshes\"", "\"body\": \"sphere\"", "\"points\": 1986", "\"edges\": 5952",
                           "\"closed\": true", "\"boundary_loops\": []", "\"mean_neighbours\": 19."})
    EXPECT_NE(json.find(part), std::string::npos) << part << " not in\n" << json;
}

}  // namespace
}  // namespace softlab
