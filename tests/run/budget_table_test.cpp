// SPDX-License-Identifier: MIT
// softlab run --force-budget: one CSV row per frame, body and term; the same state hash as the
// run without it; force_* arrays in the vtp frames equal to the budget's forces.
#include "run/budget_table.hpp"
#include "run/runner.hpp"
#include "run/vtk_frames.hpp"
#include "solver/scene/builtin_scenes.hpp"
#include "test_util.hpp"

#include <cstring>
#include <sstream>

namespace softlab {
namespace {

TEST(BudgetTable, ARunWithABudgetHasTheSameStateAndOneRowPerFrameBodyAndTerm) {
  test::TempDir dir;
  Scene scene = load_scene("default");
  RunOptions o;
  o.frames = 12;
  o.progress = false;
  o.stop_on_signal = false;
  std::ostringstream log;
  const RunResult plain = run_scene(scene, o, log);
  o.force_budget = dir.path() / "budget.csv";
  const RunResult measured = run_scene(scene, o, log);
  EXPECT_EQ(plain.state_hash, measured.state_hash);
  std::istringstream csv(test::read_text(o.force_budget));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "frame,time,body,term,weight,rms,max,net_x,net_y,net_z");
  std::size_t rows = 0;
  while (std::getline(csv, line)) ++rows;
  EXPECT_EQ(rows, std::size_t(o.frames + 1) * kForceTermCount);
  for (const ForceTermInfo& term : kForceTerms) EXPECT_NE(measured.force_budget.find(term.name), std::string::npos);
}

TEST(BudgetTable, VtpFramesCarryEachComputedTermsForce) {
  Scene scene = load_scene("default");
  scene.bodies[0].weights.gamma = 0;  // no gas: no force_volume array
  World<double> w(scene);
  ForceBudget<double> budget(w);
  for (int k = 0; k < 10; ++k) w.advance_frame();
  budget.measure(w);
  const VtkPolyData d = body_frame(w, 0, &budget);
  EXPECT_EQ(d.point_array("force_volume"), nullptr);
  for (std::size_t t : {term_index("body"), term_index("fluid"), term_index("gravity"), term_index("collision")}) {
    const VtkArray* a = d.point_array("force_" + std::string(kForceTerms[t].name));
    ASSERT_NE(a, nullptr) << kForceTerms[t].name;
    const auto f = w.bodies()[0].in_user_order(budget.force(0, t));  // frames use the mesh's numbering
    ASSERT_EQ(a->bytes.size(), f.size() * sizeof(f[0]));
    EXPECT_EQ(std::memcmp(a->bytes.data(), f.data(), a->bytes.size()), 0);
  }
}

}  // namespace
}  // namespace softlab
