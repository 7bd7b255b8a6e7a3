// softlab — the command-line front end: run scenes, list what is built in.
#include "neighbors/neighbor_search.hpp"
#include "solver/runner.hpp"
#include "solver/scene/builtin_scenes.hpp"
#include "solver/scene/scene.hpp"
#include "solver/simulation_error.hpp"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <iostream>

namespace {

using namespace softlab;

int cmd_list() {
  std::cout << "scenes (built in; also any .toml file path):\n";
  for (const BuiltinScene& b : builtin_scenes()) {
    std::string description;
    try {
      description = parse_scene(b.text, b.name, mesh_dir()).description;
    } catch (const std::exception& e) {
      description = std::string("(cannot be read: ") + e.what() + ")";
    }
    std::printf("  %-20s %s\n", std::string(b.name).c_str(), description.c_str());
  }
  std::cout << "integrators:\n";
  for (IntegratorKind k : all_integrators()) std::cout << "  " << to_string(k) << "\n";
  std::cout << "neighbour-search backends:\n";
  for (std::string_view n : neighbors::backend_names()) std::cout << "  " << n << "\n";
  return 0;
}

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
};

int cmd_run(const RunArgs& a) {
  Scene scene = load_scene(a.scene);
  if (!a.backend.empty()) {
    (void)neighbors::make_neighbor_search<double>(a.backend);  // refuses unknown names
    scene.backend = a.backend;
  }
  if (!a.integrator.empty()) {
    const auto k = integrator_from_string(a.integrator);
    if (!k) throw InputError("--integrator: unknown integrator '" + a.integrator + "' (see softlab list)");
    scene.integrator = *k;
  }
  RunOptions o;
  o.frames = a.frames;
  o.threads = a.threads;
  o.single_precision = a.precision == "float";
  if (!a.no_csv) o.csv = a.csv.empty() ? scene.name + ".csv" : a.csv;
  o.frames_dir = a.frames_out;
  o.every = a.every;
  o.frame_format = a.format;
  const RunResult r = run_scene(scene, o, std::cerr);
  std::printf("frames: %d\nwall time: %.3f s (%.3f ms/frame)\nstate hash: %016llx\n", r.frames_done,
              r.wall_seconds, r.frames_done ? 1e3 * r.wall_seconds / r.frames_done : 0.0,
              static_cast<unsigned long long>(r.state_hash));
  if (!o.csv.empty()) std::printf("csv: %s\n", o.csv.string().c_str());
  if (r.failed) {
    std::fprintf(stderr, "softlab: simulation stopped: %s\n", r.error.c_str());
    if (!o.csv.empty())
      std::fprintf(stderr, "softlab: the %d finished frame(s) are kept in %s\n", r.frames_done,
                   o.csv.string().c_str());
    return 3;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"softlab — a performance lab for the general soft body model.\n"
               "Exit status: 0 ok, 1 bad input, 2 bad usage, 3 the simulation blew up."};
  app.require_subcommand(1);

  CLI::App* list = app.add_subcommand("list", "List built-in scenes, integrators and neighbour-search backends");

  RunArgs run_args;
  CLI::App* run = app.add_subcommand("run", "Run a scene and write a per-frame CSV");
  run->add_option("scene", run_args.scene, "Scene file (.toml) or built-in scene name")
      ->capture_default_str();
  run->add_option("--frames", run_args.frames, "Frames to run (default: the scene's)");
  run->add_option("--threads", run_args.threads, "Worker threads (0 = all cores)")
      ->check(CLI::NonNegativeNumber);
  run->add_option("--csv", run_args.csv, "Per-frame CSV output (default: SCENE_NAME.csv)");
  run->add_flag("--no-csv", run_args.no_csv, "Do not write a CSV");
  run->add_option("--frames-out", run_args.frames_out, "Folder for mesh frames (OBJ or PLY)");
  run->add_option("--every", run_args.every, "Write a mesh frame every K frames")
      ->capture_default_str()->check(CLI::PositiveNumber);
  run->add_option("--format", run_args.format, "Mesh frame format")
      ->capture_default_str()->check(CLI::IsMember({"obj", "ply"}));
  run->add_option("--backend", run_args.backend, "Neighbour-search backend (overrides the scene)");
  run->add_option("--integrator", run_args.integrator, "Integrator (overrides the scene)");
  run->add_option("--precision", run_args.precision, "Floating-point type of the solver")
      ->capture_default_str()->check(CLI::IsMember({"float", "double"}));

  CLI11_PARSE(app, argc, argv);
  try {
    if (*list) return cmd_list();
    if (*run) return cmd_run(run_args);
  } catch (const InputError& e) {
    std::fprintf(stderr, "softlab: error: %s\n", e.what());
    return 1;
  } catch (const SimulationError& e) {
    std::fprintf(stderr, "softlab: simulation stopped: %s\n", e.what());
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "softlab: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
