// SPDX-License-Identifier: MIT
// The fluid map's findings (tools/fluid_map.py, results/experiments/README.md "The fluid map"),
// each as the direction it showed, on runs shorter than the map's. The wine-glass blob at
// Table 5-1's weights; beta, the fluid strength S and the pressure form as the map sets them.
#include "labelled_sweep.hpp"

#include <gtest/gtest.h>

namespace softlab::lab {
namespace {

struct Map : LabelledSweep {
  using LabelledSweep::LabelledSweep;
  [[nodiscard]] const RunResult& operator[](const std::string& label) const { return runs.at(label).result; }
  [[nodiscard]] double end(const std::string& label, Measure m) const { return runs.at(label).result.measures.end[m]; }
  [[nodiscard]] double volume_end(const std::string& label) const {
    return end(label, Measure::enclosed_volume) / runs.at(label).rest_volume;
  }
  [[nodiscard]] double volume_min(const std::string& label) const {
    return runs.at(label).result.measures.min[Measure::enclosed_volume] / runs.at(label).rest_volume;
  }
};

// Symmetric form: at S = 1 the fluid holds the blob together on impact. Less undulation and
// less shape change after it, and more volume through it, than without (map, 3,000 frames:
// undulation 0.09-0.10 against 0.20, shape change 0.35-0.42 against 0.82, smallest volume
// 0.27-0.28 against 0.08). 1,400 frames reach past the impact, not the settled end.
TEST(FluidMap, TheSymmetricFormSmoothsTheGlassBlobAndKeepsItsVolume) {
  const Map m("wine_glass", {parse_axis("beta=0,1,2")}, 1400, {{"strength", "1"}, {"pressure_form", "symmetric"}});
  for (const char* b : {"beta=0", "beta=1", "beta=2"})
    ASSERT_EQ(run_status(m[b]), "completed") << b << ": " << m[b].error;
  for (const char* b : {"beta=1", "beta=2"}) {
    EXPECT_LT(m.end(b, Measure::undulation), 0.8 * m.end("beta=0", Measure::undulation)) << b;
    EXPECT_LT(m.end(b, Measure::shape_change), 0.8 * m.end("beta=0", Measure::shape_change)) << b;
    EXPECT_GT(m.volume_min(b), 2.0 * m.volume_min("beta=0")) << b;
  }
}

// The seed's printed form at S = 0.01: more undulation with more beta, as the seed says of B and
// C, but on a body that loses its volume (map: undulation 0.29, 0.54 at beta 1, 2 against 0.20;
// volume 0.40, 0.11 against 0.50). At S = 1 it does not survive its first 200 frames.
TEST(FluidMap, TheSeedsFormRipplesAsItCollapsesAndBlowsUpFromStrengthOne) {
  const Map weak("wine_glass", {parse_axis("beta=0,1,2")}, 1400,
                 {{"strength", "0.01"}, {"pressure_form", "seed_difference"}});
  for (const char* b : {"beta=0", "beta=1", "beta=2"})
    ASSERT_EQ(run_status(weak[b]), "completed") << b << ": " << weak[b].error;
  EXPECT_GT(weak.end("beta=2", Measure::undulation), weak.end("beta=1", Measure::undulation));
  EXPECT_GT(weak.end("beta=1", Measure::undulation), weak.end("beta=0", Measure::undulation));
  EXPECT_LT(weak.volume_end("beta=2"), weak.volume_end("beta=0"));

  const Map strong("wine_glass", {parse_axis("pressure_form=symmetric,seed_difference")}, 300, {{"strength", "1"}});
  EXPECT_EQ(run_status(strong["pressure_form=symmetric"]), "completed") << strong["pressure_form=symmetric"].error;
  EXPECT_EQ(run_status(strong["pressure_form=seed_difference"]), "blew_up");
}

}  // namespace
}  // namespace softlab::lab
