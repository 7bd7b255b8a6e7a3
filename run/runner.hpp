// SPDX-License-Identifier: MIT
// Runs a scene frame by frame through the run loop, with its outputs as sinks: the per-frame
// CSV (flushed row by row), mesh frames, the progress line and the summary JSON. A blow-up
// stops the run with every row kept; Ctrl-C or SIGTERM ends it after a whole frame.
#pragma once

#include "run/frame_table.hpp"
#include "solver/mesh/mesh_report.hpp"
#include "solver/scene/scene.hpp"
#include "solver/world/force_budget.hpp"

#include <array>
#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <string>
#include <utility>
#include <vector>

namespace softlab::inline run {

struct RunOptions {
  int frames = -1;  // -1: the scene's frame count
  int threads = 0;  // 0: all cores
  bool single_precision = false;
  std::filesystem::path csv;           // empty: no CSV
  std::filesystem::path frames_dir;    // empty: no mesh frames
  int every = 10;                      // write a mesh frame every K frames (softlab run and sweep: --every)
  std::string frame_format = "obj";    // obj | ply | vtp (run/vtk_frames.hpp)
  std::filesystem::path summary;       // empty: none. A JSON status file, rewritten atomically
  std::filesystem::path force_budget;  // empty: none. Each term's forces per frame (run/budget_table.hpp)
  bool progress = true;
  bool stop_on_signal = true;  // SIGINT/SIGTERM/SIGHUP/SIGPIPE end the run after the current frame
  // false: each output path is one the user named (its folder made when missing, a link to a
  // regular file followed). true: the outputs are softlab's own names in a folder it owns (a
  // sweep's --out, a per-run frames folder): never written through a link (core/files.hpp).
  bool owned_outputs = false;
};

struct RunResult {
  int frames_done = 0;
  int frames_requested = 0;
  bool failed = false;     // the simulation blew up
  int interrupted_by = 0;  // the signal that stopped the run, or 0
  std::string error;       // the blow-up message when failed
  double wall_seconds = 0;
  std::uint64_t state_hash = 0;
  MeasureTrack measures;     // first, last, smallest and largest of each measure over the frames
  std::string force_budget;  // the force budget's summary (RunOptions::force_budget), or empty
  std::array<double, kForceTermCount> budget_share{}, budget_ms{};  // per term (force_budget.hpp), when measured
  struct Fluid {  // per body with β > 0: its fluid strength and the gas constant it gives
    std::string body;
    double strength, k;
  };
  std::vector<Fluid> fluid;
  std::vector<std::pair<std::string, MeshReport>> meshes;  // per body made from a mesh: its report
};

// "completed", "interrupted" or "blew_up".
[[nodiscard]] std::string_view run_status(const RunResult& r);

// Before anything is written, refuses (UsageError) an output that is one of the scene's inputs
// (its file, a body's or collider's mesh) or another output of the run, naming both.
RunResult run_scene(const Scene& scene, const RunOptions& options, std::ostream& log);

// The scene's input files: its own and every mesh it reads, each with what it is for messages.
[[nodiscard]] std::vector<std::pair<std::filesystem::path, std::string>> scene_inputs(const Scene& scene);

}  // namespace softlab::run
