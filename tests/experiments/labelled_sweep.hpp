// SPDX-License-Identifier: MIT
// A sweep of a built-in scene into a fresh folder, its runs by label ("beta=1"): the experiments
// tests' common fixture.
#pragma once

#include "lab/sweep.hpp"
#include "test_util.hpp"

#include <map>
#include <sstream>

namespace softlab::lab {

struct LabelledSweep {
  test::TempDir dir;
  std::map<std::string, SweepRun> runs;  // by label
  LabelledSweep(const std::string& scene, std::vector<SweepAxis> axes, int frames, std::vector<Override> fixed = {}) {
    SweepOptions o;
    o.scene = scene;
    o.axes = std::move(axes);
    o.fixed = std::move(fixed);
    o.run.frames = frames;
    o.out = dir.path();
    std::ostringstream log;
    for (SweepRun& r : run_sweep(o, log)) runs[r.label] = std::move(r);
  }
};

}  // namespace softlab::lab
