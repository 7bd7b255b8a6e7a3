// Runs a scene frame by frame: progress, a per-frame CSV flushed row by row, optional mesh
// frames, and a clean stop with every row kept when the simulation blows up.
#pragma once

#include "solver/scene/scene.hpp"
#include "solver/world.hpp"

#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <string>

namespace softlab {

struct RunOptions {
  int frames = -1;   // -1: the scene's frame count
  int threads = 0;   // 0: all cores
  bool single_precision = false;
  std::filesystem::path csv;         // empty: no CSV
  std::filesystem::path frames_dir;  // empty: no mesh frames
  int every = 1;                     // write a mesh frame every K frames
  std::string frame_format = "obj";  // obj | ply
  std::filesystem::path summary;     // empty: none. A JSON status file, rewritten atomically
  bool progress = true;
  bool stop_on_signal = true;        // SIGINT/SIGTERM end the run after the current frame
};

// What a run's rows add up to (the sweep's summary row).
struct RunMeasures {
  double volume_start = 0, volume_end = 0, volume_min = 0, volume_max = 0;  // enclosed, m³
  double roughness_start = 0, roughness_end = 0, roughness_max = 0;
  double shape_change_end = 0, shape_change_max = 0;
  double lowest_end = 0, com_y_end = 0, kinetic_end = 0;
  std::size_t inside_walls_end = 0, inside_walls_max = 0, leaked_end = 0, leaked_max = 0;
};

struct RunResult {
  int frames_done = 0;
  int frames_requested = 0;
  bool failed = false;        // the simulation blew up
  int interrupted_by = 0;     // the signal that stopped the run, or 0
  std::string error;          // the blow-up message when failed
  double wall_seconds = 0;
  std::uint64_t state_hash = 0;
  RunMeasures measures;
};

// The CSV header the runner writes (one row per frame, frame 0 = the initial state).
[[nodiscard]] std::string csv_header();

// "completed", "interrupted" or "blew_up".
[[nodiscard]] std::string_view run_status(const RunResult& r);

RunResult run_scene(const Scene& scene, const RunOptions& options, std::ostream& log);

}  // namespace softlab
