// SPDX-License-Identifier: MIT
// The seed's findings on its own scenes (chapters 5 and 6), each with its tolerance. Shorter
// runs than the committed results (results/experiments), sized for the test suite; the
// findings this model does not reproduce are reported in results/experiments/README.md and
// have no test here.
#include "labelled_sweep.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <sstream>

namespace softlab::lab {
namespace {

// One column of a run's CSV, by name, frame by frame.
std::vector<double> column(const std::filesystem::path& csv, const std::string& name) {
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  {
    std::stringstream ls(line);
    for (std::string cell; std::getline(ls, cell, ',');) header.push_back(cell);
  }
  const auto at = std::find(header.begin(), header.end(), name) - header.begin();
  EXPECT_LT(std::size_t(at), header.size()) << name;
  std::vector<double> out;
  while (std::getline(in, line)) {
    std::stringstream ls(line);
    std::string cell;
    for (long k = 0; k <= at && std::getline(ls, cell, ','); ++k) {
    }
    out.push_back(std::stod(cell));
  }
  return out;
}

double mean_of_last(const std::vector<double>& v, std::size_t n) {
  double s = 0;
  for (std::size_t k = v.size() - n; k < v.size(); ++k) s += v[k];
  return s / double(n);
}

struct Sweep : LabelledSweep {
  Sweep(const std::string& scene, std::vector<SweepAxis> axes, int frames, std::vector<Override> fixed = {})
      : LabelledSweep(scene, std::move(axes), frames, std::move(fixed)) {
    for (const auto& [label, r] : runs) EXPECT_EQ(run_status(r.result), "completed") << label << ": " << r.result.error;
  }
  const SweepRun& operator[](const std::string& label) const { return runs.at(label); }
  [[nodiscard]] double rel_volume_tail(const std::string& label, std::size_t frames) const {
    const SweepRun& r = runs.at(label);
    return mean_of_last(column(r.csv, "enclosed_volume"), frames) / r.rest_volume;
  }
};

TEST(SeedFindings, WineGlassPressureKeepsVolumeAndNoPressureCollapsesLikeCloth) {
  const Sweep s("wine_glass", {parse_axis("case=A,D,E,F")}, 2500);
  // D and E (γ = 5) stay inflated like rubber balls: mean volume over the last 500 frames
  // above the rest volume (seen: about 1.5–1.7); A (γ = 1) keeps less; F (γ = 0) collapses.
  EXPECT_GT(s.rel_volume_tail("case=D", 500), 1.0);
  EXPECT_GT(s.rel_volume_tail("case=E", 500), 1.0);
  EXPECT_GT(s.rel_volume_tail("case=D", 500), s.rel_volume_tail("case=A", 500));
  EXPECT_LT(s.rel_volume_tail("case=F", 500), 0.2);  // "well below rest" (seen: under 0.01)
}

TEST(SeedFindings, PointCollidersLeakAndExactCollidersDoNot) {
  const Sweep s("wine_glass", {parse_axis("collider_mode=points,triangles")}, 1500, {{"case", "A"}});
  const MeasureTrack& points = s["collider_mode=points"].result.measures;
  const MeasureTrack& exact = s["collider_mode=triangles"].result.measures;
  EXPECT_GT(points.max[Measure::leaked], 100.0);  // the blob falls through the 290 glass vertices
  EXPECT_GT(points.max[Measure::inside_walls], 50.0);
  EXPECT_EQ(exact.max[Measure::leaked], 0.0);
  EXPECT_EQ(exact.max[Measure::inside_walls], 0.0);
  EXPECT_GT(points.end[Measure::com_y] + 1.0, 0.0);  // it fell, but not through the table
}

TEST(SeedFindings, FaceBloatsMoreWithMoreGas) {
  const Sweep s("face", {parse_axis("case=A,B,C")}, 1000);
  const double a = s["case=A"].result.measures.end[Measure::enclosed_volume] / s["case=A"].rest_volume;
  const double b = s["case=B"].result.measures.end[Measure::enclosed_volume] / s["case=B"].rest_volume;
  const double c = s["case=C"].result.measures.end[Measure::enclosed_volume] / s["case=C"].rest_volume;
  EXPECT_GT(a, 1.05);
  EXPECT_GT(b, 1.1 * a);
  EXPECT_GT(c, 1.1 * b);
  EXPECT_GT(s["case=C"].result.measures.end[Measure::shape_change],
            s["case=A"].result.measures.end[Measure::shape_change]);
}

// Volume relative to rest at the end of each exhalation (frames 400, 800, ...).
std::vector<double> exhaled(const SweepRun& r) {
  const auto v = column(r.csv, "enclosed_volume");
  std::vector<double> out;
  for (std::size_t f = 400; f < v.size(); f += 400) out.push_back(v[f] / r.rest_volume);
  return out;
}

TEST(SeedFindings, LungsReturnWithAlphaThreeAndKeepAirWithMoreGas) {
  const Sweep s("lungs", {parse_axis("case=t61C,t62B,t62C")}, 1200);
  // α = 3 (Table 6-1 C): back near the starting volume after every exhalation. The curve itself
  // ends exhalation at V/V0 = 1.038; the lungs end within 12 % of the start (seen: 1.10–1.11).
  for (double v : exhaled(s["case=t61C"])) EXPECT_NEAR(v, 1.0, 0.12);
  // γ = 1.5 and 2 (Table 6-2 B, C) keep more air than γ = 1 after every exhalation.
  const auto g1 = exhaled(s["case=t61C"]), g15 = exhaled(s["case=t62B"]), g2 = exhaled(s["case=t62C"]);
  for (std::size_t k = 0; k < g1.size(); ++k) {
    EXPECT_GT(g15[k], g1[k] + 0.01) << k;
    EXPECT_GT(g2[k], g15[k] + 0.01) << k;
  }
}

}  // namespace
}  // namespace softlab::lab
