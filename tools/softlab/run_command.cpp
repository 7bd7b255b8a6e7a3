// SPDX-License-Identifier: MIT
// softlab run: one scene, its CSV, summary and mesh frames.
#include "commands.hpp"
#include "core/files.hpp"
#include "run/runner.hpp"
#include "solver/scene/schema.hpp"

#include <cstdio>
#include <iostream>
#include <memory>

namespace softlab::cli {

namespace {

struct RunArgs {
  std::string scene = "default";
  int frames = -1;
  int threads = 0;
  std::string csv;
  bool no_csv = false;
  std::string frames_out;
  int every = 10;
  std::string format = "obj";
  std::string backend;
  std::string integrator;
  std::string precision = "double";
  std::string summary;
  std::string force_budget;
  bool force_budget_given = false;  // --force-budget with or without its FILE
  std::vector<std::string> set;
  std::string preset;
};

// The default CSV's name: the scene's name made a safe file name (a name is not a path: "../x"
// or "/etc/x" stays in the working folder), else the scene file's stem.
std::string default_csv(const RunArgs& a, const Scene& scene) {
  return files::safe_name(scene.name, std::filesystem::path(a.scene).stem().string()) + ".csv";
}

RunOptions options_of(const RunArgs& a, const Scene& scene) {
  RunOptions o;
  o.threads = a.threads;
  o.single_precision = a.precision == "float";
  if (!a.no_csv) o.csv = a.csv.empty() ? default_csv(a, scene) : a.csv;
  if (!a.summary.empty())
    o.summary = a.summary;
  else if (!o.csv.empty())
    o.summary = o.csv.parent_path() / (o.csv.stem().string() + ".summary.json");
  o.frames_dir = a.frames_out;
  o.every = a.every;
  o.frame_format = a.format;
  if (a.force_budget_given)  // beside the CSV, as the summary is, unless a file is named
    o.force_budget = !a.force_budget.empty() ? std::filesystem::path(a.force_budget)
                     : o.csv.empty() ? std::filesystem::path(files::safe_name(scene.name, "run") + ".budget.csv")
                                     : o.csv.parent_path() / (o.csv.stem().string() + ".budget.csv");
  return o;
}

int run_command(const RunArgs& a) {
  const Scene scene = load_scene(a.scene, overrides_of(a.set, a.preset, {a.backend, a.integrator, a.frames}));
  const RunOptions o = options_of(a, scene);
  const RunResult r = run_scene(scene, o, std::cerr);
  std::printf("frames: %d\nwall time: %.3f s (%.3f ms/frame)\nstate hash: %016llx\n", r.frames_done, r.wall_seconds,
              r.frames_done ? 1e3 * r.wall_seconds / r.frames_done : 0.0,
              static_cast<unsigned long long>(r.state_hash));
  if (!o.csv.empty()) std::printf("csv: %s\n", o.csv.string().c_str());
  if (!o.summary.empty())
    std::printf("summary: %s (%s)\n", o.summary.string().c_str(), std::string(run_status(r)).c_str());
  if (!o.force_budget.empty())
    std::printf("force budget: %s\n%s", o.force_budget.string().c_str(), r.force_budget.c_str());
  if (r.interrupted_by) {
    std::fprintf(stderr, "softlab: interrupted by signal %d after frame %d; the CSV holds every finished frame\n",
                 r.interrupted_by, r.frames_done);
    return 128 + r.interrupted_by;
  }
  if (r.failed) {
    std::fprintf(stderr, "softlab: simulation stopped: %s\n", r.error.c_str());
    if (!o.csv.empty())
      std::fprintf(stderr, "softlab: the %d finished frame(s) are kept in %s\n", r.frames_done, o.csv.string().c_str());
    return 3;
  }
  return 0;
}

}  // namespace

Handler add_run(CLI::App& sub) {
  auto a = std::make_shared<RunArgs>();
  sub.add_option("scene", a->scene, "Scene file (.toml) or built-in scene name")->capture_default_str();
  sub.add_option("--frames", a->frames, "Frames to run (default: the scene's; --set frames=N)")
      ->check(CLI::NonNegativeNumber);
  add_threads_option(sub, a->threads);
  sub.add_option("--csv", a->csv, "Per-frame CSV output (default: SCENE_NAME.csv; softlab list --columns)");
  sub.add_flag("--no-csv", a->no_csv, "Do not write a CSV");
  sub.add_option("--frames-out", a->frames_out,
                 "Folder for mesh frames (OBJ, PLY, or VTK with a .pvd time series: --format vtp)");
  sub.add_option("--every", a->every, "Write a mesh frame every K frames")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  sub.add_option("--format", a->format, "Mesh frame format: obj, ply, or vtp (ParaView, softlab view)")
      ->capture_default_str()
      ->check(CLI::IsMember({"obj", "ply", "vtp"}));
  sub.add_option("--backend", a->backend, "Neighbour-search backend: --set backend=NAME (softlab list)");
  sub.add_option("--integrator", a->integrator, "Integrator: --set integrator=NAME (softlab list)");
  add_precision_option(sub, a->precision);
  sub.add_option_function<std::string>(
         "--force-budget",
         [a](const std::string& file) {
           a->force_budget = file;
           a->force_budget_given = true;
         },
         "[FILE] Each term of eq. 3.1 and the collision response per frame and body (CSV: rms, max, net; "
         "default beside the CSV, CSV_STEM.budget.csv), a closing summary, and force_* arrays in vtp frames")
      ->expected(0, 1);
  sub.add_option("--summary", a->summary, "Run status JSON (default: beside the CSV, CSV_STEM.summary.json)");
  sub.add_option("--set", a->set,
                 "KEY=VALUE: change the scene (repeatable). Keys: " + short_key_names() +
                     ", dotted paths, case=NAME, preset=NAME (softlab list --keys)");
  sub.add_option("--preset", a->preset, "A published model's weights (softlab list)");
  add_limit_option(sub);
  return [a] { return run_command(*a); };
}

}  // namespace softlab::cli
