// SPDX-License-Identifier: MIT
// Behaviour that must not move: the state hashes and the default scene's CSV of a reference run
// made before the layer restructuring (tests/data/reference_*). A change meant to alter the
// trajectories (a new force form, say) updates these files in the same commit and says why.
#include "run/runner.hpp"
#include "run/thread_limit.hpp"
#include "solver/world/world.hpp"
#include "test_util.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

namespace softlab {
namespace {

struct Reference {
  std::string scene, precision;
  int frames = 0, threads = 0;
  std::vector<Override> set;
  std::string hash;
};

std::vector<Reference> references() {
  std::ifstream in(std::string(SOFTLAB_TEST_DATA_DIR) + "/reference_hashes.txt");
  std::vector<Reference> out;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream words(line);
    Reference r;
    words >> r.scene >> r.precision >> r.frames >> r.threads;
    std::vector<std::string> rest;
    for (std::string w; words >> w;) rest.push_back(w);
    r.hash = rest.back();
    rest.pop_back();
    for (const std::string& w : rest) r.set.push_back(parse_override(w));
    out.push_back(std::move(r));
  }
  return out;
}

template <class Real>
std::string hash_of(const Reference& r) {
  const ThreadLimit limit(r.threads);
  World<Real> w(load_scene(r.scene, r.set));
  for (int f = 0; f < r.frames; ++f) w.advance_frame();
  char hex[32];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(w.state_hash()));
  return hex;
}

TEST(Reference, EveryStateHashOfTheReferenceRunIsUnchanged) {
  const std::vector<Reference> refs = references();
  ASSERT_GE(refs.size(), 20u);
  for (const Reference& r : refs) {
    std::string label = r.scene + " " + r.precision + " " + std::to_string(r.frames) + " frames";
    for (const Override& o : r.set) label += " " + o.key + "=" + o.value;
    EXPECT_EQ(r.precision == "float" ? hash_of<float>(r) : hash_of<double>(r), r.hash) << label;
  }
}

// The CSV without its ms_* columns (wall times).
std::vector<std::string> without_timings(const std::string& text) {
  std::vector<std::string> rows;
  std::istringstream in(text);
  std::vector<bool> keep;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> cells;
    std::istringstream cs(line);
    for (std::string c; std::getline(cs, c, ',');) cells.push_back(c);
    if (keep.empty())
      for (const std::string& c : cells) keep.push_back(c.rfind("ms_", 0) != 0);
    std::string row;
    for (std::size_t k = 0; k < cells.size() && k < keep.size(); ++k)
      if (keep[k]) row += (row.empty() ? "" : ",") + cells[k];
    rows.push_back(row);
  }
  return rows;
}

TEST(Reference, TheDefaultScenesCsvIsUnchangedTimingAside) {
  test::TempDir dir;
  RunOptions o;
  o.frames = 60;
  o.csv = dir.path() / "default.csv";
  o.progress = false;
  o.stop_on_signal = false;
  std::ostringstream log;
  (void)run_scene(load_scene("default", std::vector<Override>{{"k", "0.05"}}), o, log);  // the recorded gas constant
  const auto got = without_timings(test::read_text(o.csv));
  const auto want = without_timings(test::read_text(std::string(SOFTLAB_TEST_DATA_DIR) + "/reference_default.csv"));
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t k = 0; k < got.size(); ++k) EXPECT_EQ(got[k], want[k]) << "row " << k;
}

}  // namespace
}  // namespace softlab
