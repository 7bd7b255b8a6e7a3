// softlab — the command-line front end: run scenes, list what is built in.
#include "lab/studies.hpp"
#include "lab/sweep.hpp"
#include "neighbors/neighbor_search.hpp"
#include "solver/mesh/mesh_io.hpp"
#include "solver/runner.hpp"
#include "solver/scene/builtin_scenes.hpp"
#include "solver/scene/scene.hpp"
#include "solver/simulation_error.hpp"
#include "solver/stop_signal.hpp"

#include <CLI/CLI.hpp>
#include <tbb/global_control.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <optional>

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
    const auto cases = scene_cases(b.name);
    if (!cases.empty()) {
      std::string names;
      for (const auto& c : cases) names += (names.empty() ? "" : ",") + c;
      std::printf("  %-20s cases (--set case=...): %s\n", "", names.c_str());
    }
  }
  std::cout << "presets (seed 3.3; softlab run SCENE --preset NAME, or --set preset=NAME):\n";
  for (const Preset& p : presets())
    std::printf("  %-18s %-6s a=%g b=%g g=%g d=%g  on '%s': %s\n", std::string(p.name).c_str(),
                std::string(p.section).c_str(), p.weights.alpha, p.weights.beta, p.weights.gamma,
                p.weights.delta, std::string(p.scene).c_str(), std::string(p.model).c_str());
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
  std::string summary;
  std::vector<std::string> set;
  std::string preset;
};

std::vector<Override> overrides_of(const std::vector<std::string>& set, const std::string& preset) {
  std::vector<Override> out;
  if (!preset.empty()) out.push_back({"preset", preset});
  for (const std::string& s : set) out.push_back(parse_override(s));
  return out;
}

int cmd_run(const RunArgs& a) {
  Scene scene = load_scene(a.scene, overrides_of(a.set, a.preset));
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
  if (!a.summary.empty()) o.summary = a.summary;
  else if (!o.csv.empty()) o.summary = o.csv.parent_path() / (o.csv.stem().string() + ".summary.json");
  o.frames_dir = a.frames_out;
  o.every = a.every;
  o.frame_format = a.format;
  const RunResult r = run_scene(scene, o, std::cerr);
  std::printf("frames: %d\nwall time: %.3f s (%.3f ms/frame)\nstate hash: %016llx\n", r.frames_done,
              r.wall_seconds, r.frames_done ? 1e3 * r.wall_seconds / r.frames_done : 0.0,
              static_cast<unsigned long long>(r.state_hash));
  if (!o.csv.empty()) std::printf("csv: %s\n", o.csv.string().c_str());
  if (!o.summary.empty()) std::printf("summary: %s (%s)\n", o.summary.string().c_str(), std::string(run_status(r)).c_str());
  if (r.interrupted_by) {
    std::fprintf(stderr, "softlab: interrupted by signal %d after frame %d; the CSV holds every finished frame\n",
                 r.interrupted_by, r.frames_done);
    return 128 + r.interrupted_by;
  }
  if (r.failed) {
    std::fprintf(stderr, "softlab: simulation stopped: %s\n", r.error.c_str());
    if (!o.csv.empty())
      std::fprintf(stderr, "softlab: the %d finished frame(s) are kept in %s\n", r.frames_done,
                   o.csv.string().c_str());
    return 3;
  }
  return 0;
}

struct NeighborArgs {
  std::string file;
  std::string backend = "grid";
  double radius = 0;
  std::string pairs;
  int threads = 0;
  int repeat = 3;
  std::string precision = "double";
};

struct BackendRun {
  std::string name;
  Csr lists;
  double best_ms = 0;  // build + query_all, best of the repeats
  std::size_t memory = 0;
};

template <class Real>
BackendRun run_backend(std::string_view name, const std::vector<Vec3<Real>>& pts, Real radius, int repeat) {
  BackendRun r;
  r.name = std::string(name);
  auto search = neighbors::make_neighbor_search<Real>(name);
  r.best_ms = std::numeric_limits<double>::infinity();
  for (int k = 0; k < repeat; ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    search->build(pts, radius);
    search->query_all(r.lists);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    r.best_ms = std::min(r.best_ms, ms);
  }
  r.memory = search->memory_bytes();
  return r;
}

std::size_t pair_count(const Csr& lists) { return lists.items.size() / 2; }

void write_pairs(const std::filesystem::path& file, const Csr& lists) {
  std::string out = "i,j\n";
  char buf[32];
  for (std::size_t i = 0; i < lists.rows(); ++i)
    for (Index j : lists.row(i))
      if (j > i) {
        const int len = std::snprintf(buf, sizeof buf, "%zu,%u\n", i, j);
        out.append(buf, static_cast<std::size_t>(len));
      }
  write_file_atomic(file, out);
}

template <class Real>
int neighbors_with(const NeighborArgs& a) {
  const std::vector<Vec3d> input = read_point_set(a.file);
  std::vector<Vec3<Real>> pts(input.size());
  for (std::size_t i = 0; i < input.size(); ++i) pts[i] = input[i].cast<Real>();
  const Real radius = static_cast<Real>(a.radius);
  std::printf("%zu points from %s, radius %g, %s\n", pts.size(), a.file.c_str(), a.radius,
              sizeof(Real) == 4 ? "float" : "double");
  if (a.backend != "all") {
    const BackendRun r = run_backend<Real>(a.backend, pts, radius, a.repeat);
    std::printf("backend %s: %zu pairs, %.2f neighbours per point, %.3f ms (build + query, best of %d), %zu bytes\n",
                r.name.c_str(), pair_count(r.lists),
                pts.empty() ? 0.0 : double(r.lists.items.size()) / double(pts.size()), r.best_ms, a.repeat,
                r.memory);
    if (!a.pairs.empty()) {
      write_pairs(a.pairs, r.lists);
      std::printf("pairs: %s\n", a.pairs.c_str());
    }
    return 0;
  }
  const BackendRun reference = run_backend<Real>("brute", pts, radius, a.repeat);
  std::printf("%-14s %12s %14s %12s %s\n", "backend", "ms", "memory_bytes", "pairs", "agrees_with_brute");
  int disagreements = 0;
  for (std::string_view name : neighbors::backend_names()) {
    const BackendRun r = name == "brute" ? reference : run_backend<Real>(name, pts, radius, a.repeat);
    const bool same = r.lists.offsets == reference.lists.offsets && r.lists.items == reference.lists.items;
    disagreements += same ? 0 : 1;
    std::printf("%-14s %12.3f %14zu %12zu %s\n", r.name.c_str(), r.best_ms, r.memory, pair_count(r.lists),
                same ? "yes" : "NO");
  }
  if (!a.pairs.empty()) {
    write_pairs(a.pairs, reference.lists);
    std::printf("pairs: %s\n", a.pairs.c_str());
  }
  if (disagreements) {
    std::fprintf(stderr, "softlab: %d backend(s) disagree with brute\n", disagreements);
    return 4;
  }
  return 0;
}

int cmd_neighbors(const NeighborArgs& a) {
  if (!(a.radius > 0) || !std::isfinite(a.radius))
    throw InputError("--radius must be positive and finite (got " + std::to_string(a.radius) + ")");
  if (a.backend != "all") (void)neighbors::make_neighbor_search<double>(a.backend);  // name check
  std::optional<tbb::global_control> limit;
  if (a.threads > 0) limit.emplace(tbb::global_control::max_allowed_parallelism, std::size_t(a.threads));
  return a.precision == "float" ? neighbors_with<float>(a) : neighbors_with<double>(a);
}

struct SweepArgs {
  std::string scene;
  std::vector<std::string> set;
  std::vector<std::string> fixed;
  std::string out;
  int jobs = 0;
  int frames = -1;
  std::string precision = "double";
  std::string frames_out;
  int every = 100;
  std::string format = "obj";
};

int cmd_sweep(const SweepArgs& a) {
  lab::SweepOptions o;
  o.scene = a.scene;
  for (const std::string& s : a.set) {
    lab::SweepAxis axis = lab::parse_axis(s);
    if (axis.values.size() == 1) o.fixed.push_back({axis.key, axis.values[0]});
    else o.axes.push_back(std::move(axis));
  }
  for (const std::string& s : a.fixed) o.fixed.push_back(parse_override(s));
  if (o.axes.empty() && !o.fixed.empty()) {  // a single run is a sweep of one
    o.axes.push_back({o.fixed.back().key, {o.fixed.back().value}});
    o.fixed.pop_back();
  }
  o.out = a.out.empty() ? std::filesystem::path("results/sweep") / std::filesystem::path(a.scene).stem()
                        : std::filesystem::path(a.out);
  o.jobs = a.jobs;
  o.frames = a.frames;
  o.single_precision = a.precision == "float";
  o.frames_dir = a.frames_out;
  o.every = a.every;
  o.frame_format = a.format;
  const auto runs = lab::run_sweep(o, std::cerr);
  int blew = 0, stopped = 0;
  for (const auto& r : runs) {
    blew += r.result.failed ? 1 : 0;
    stopped += r.result.interrupted_by ? 1 : 0;
  }
  std::printf("sweep: %zu run(s), %d blew up, %d interrupted\nsummary: %s\n", runs.size(), blew, stopped,
              (o.out / "summary.csv").string().c_str());
  if (int sig = stop_requested()) return 128 + sig;
  return 0;
}

struct AccuracyArgs {
  std::vector<std::string> studies{"all"};
  std::string out = "results/accuracy";
  bool quick = false;
  int threads = 0;
};

int cmd_accuracy(const AccuracyArgs& a) {
  std::vector<std::string> names;
  for (const std::string& s : a.studies) {
    if (s == "all")
      for (std::string_view n : lab::study_names()) names.emplace_back(n);
    else names.push_back(s);
  }
  for (const std::string& n : names)  // refuse a typo before minutes of work
    if (std::find(lab::study_names().begin(), lab::study_names().end(), n) == lab::study_names().end())
      lab::run_study(n, {}, std::cerr);
  std::optional<tbb::global_control> limit;
  if (a.threads > 0) limit.emplace(tbb::global_control::max_allowed_parallelism, std::size_t(a.threads));
  lab::StudyOptions o;
  o.out = a.out;
  o.quick = a.quick;
  const auto t0 = std::chrono::steady_clock::now();
  for (const std::string& n : names) lab::run_study(n, o, std::cout);
  std::printf("accuracy: %zu stud%s in %.1f s, CSV files in %s\n", names.size(), names.size() == 1 ? "y" : "ies",
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), a.out.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"softlab — a performance lab for the general soft body model.\n"
               "Exit status: 0 ok, 1 bad input, 2 bad usage, 3 the simulation blew up,\n"
               "4 a backend disagreed with brute (neighbors --backend all),\n"
               "128+N stopped by signal N (Ctrl-C: 130, SIGTERM: 143) after a whole frame."};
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
  run->add_option("--summary", run_args.summary,
                  "Run status JSON (default: beside the CSV, CSV_STEM.summary.json)");

  NeighborArgs nb;
  CLI::App* nbr = app.add_subcommand(
      "neighbors", "Find all point pairs within a radius in your own point set, with one or every backend");
  nbr->add_option("file", nb.file, "Points: CSV (x,y,z per line), PLY or OBJ (vertices)")->required();
  nbr->add_option("--radius", nb.radius, "Search radius (|p_i - p_j| <= radius)")->required();
  nbr->add_option("--backend", nb.backend, "Backend name, or 'all' to compare every backend with brute")
      ->capture_default_str();
  nbr->add_option("--pairs", nb.pairs, "Write the pairs i,j (i < j, sorted) to this CSV");
  nbr->add_option("--threads", nb.threads, "Worker threads (0 = all cores)")->check(CLI::NonNegativeNumber);
  nbr->add_option("--repeat", nb.repeat, "Timed repetitions (the best is reported)")
      ->capture_default_str()->check(CLI::PositiveNumber);
  nbr->add_option("--precision", nb.precision, "Floating-point type")
      ->capture_default_str()->check(CLI::IsMember({"float", "double"}));

  run->add_option("--set", run_args.set, "KEY=VALUE: change the scene (repeatable; see softlab sweep --help)");
  run->add_option("--preset", run_args.preset, "A published model's weights (softlab list)");

  SweepArgs sw;
  CLI::App* sweep = app.add_subcommand(
      "sweep", "Run a scene over the Cartesian product of --set values, in parallel; one CSV per run and summary.csv");
  sweep->add_option("scene", sw.scene, "Scene file (.toml) or built-in scene name")->required();
  sweep->add_option("--set", sw.set,
                    "KEY=V1,V2,...: a parameter and its values (repeatable). Keys: alpha beta gamma delta mass "
                    "ks kd damping h k mu rho0 pressure_form N volume area dt frames substeps integrator "
                    "backend max_speed contact_distance collider_mode, dotted paths (body.spring.ks, "
                    "simulation.dt), case=NAME ([case.NAME] of the scene), preset=NAME");
  sweep->add_option("--fix", sw.fixed, "KEY=VALUE applied to every run (repeatable)");
  sweep->add_option("--out", sw.out, "Output folder (default: results/sweep/SCENE)");
  sweep->add_option("--jobs", sw.jobs, "Runs at once (0 = one per core)")->check(CLI::NonNegativeNumber);
  sweep->add_option("--frames", sw.frames, "Frames per run (default: the scene's)");
  sweep->add_option("--precision", sw.precision, "Floating-point type")
      ->capture_default_str()->check(CLI::IsMember({"float", "double"}));
  sweep->add_option("--frames-out", sw.frames_out, "Folder for mesh frames (one subfolder per run)");
  sweep->add_option("--every", sw.every, "Write a mesh frame every K frames")->capture_default_str()->check(CLI::PositiveNumber);
  sweep->add_option("--format", sw.format, "Mesh frame format")->capture_default_str()->check(CLI::IsMember({"obj", "ply"}));

  AccuracyArgs acc;
  CLI::App* accuracy = app.add_subcommand(
      "accuracy", "The accuracy lab: error against cost, stability against stiffness, energy drift, "
                  "float against double, the seed's variants (CSV files)");
  accuracy->add_option("studies", acc.studies, "error, stability, drift, precision, variants or all")
      ->capture_default_str();
  accuracy->add_option("--out", acc.out, "Folder for the CSV files")->capture_default_str();
  accuracy->add_flag("--quick", acc.quick, "Small versions of every study (seconds, for tests)");
  accuracy->add_option("--threads", acc.threads, "Worker threads (0 = all cores)")->check(CLI::NonNegativeNumber);

  CLI11_PARSE(app, argc, argv);
  try {
    if (*list) return cmd_list();
    if (*nbr) return cmd_neighbors(nb);
    if (*run) return cmd_run(run_args);
    if (*accuracy) return cmd_accuracy(acc);
    if (*sweep) return cmd_sweep(sw);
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
