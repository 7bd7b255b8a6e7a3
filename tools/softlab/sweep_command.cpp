// SPDX-License-Identifier: MIT
// softlab sweep: a scene over the Cartesian product of --set values (lab/sweep.hpp).
#include "commands.hpp"
#include "lab/sweep.hpp"
#include "lab/sweep_files.hpp"
#include "lab/sweep_pool.hpp"
#include "run/stop_signal.hpp"
#include "solver/scene/schema.hpp"

#include <cstdio>
#include <iostream>
#include <memory>

namespace softlab::cli {

namespace {

struct SweepArgs {
  std::string scene;
  std::vector<std::string> set;
  std::vector<std::string> fixed;
  std::string out;
  int jobs = 0;
  int frames = -1;
  std::string precision = "double";
  std::string frames_out;
  int every = 10;
  std::string format = "obj";
  std::string shard;
  std::string resume;
  std::vector<std::string> merge;
  bool force_budget = false;
};

lab::SweepOptions options_of(const SweepArgs& a) {
  lab::SweepOptions o;
  o.scene = a.scene;
  for (const std::string& s : a.set) {
    lab::SweepAxis axis = lab::parse_axis(s);
    if (axis.values.size() == 1)
      o.fixed.push_back({axis.key, axis.values[0]});
    else
      o.axes.push_back(std::move(axis));
  }
  for (const std::string& s : a.fixed) o.fixed.push_back(parse_override(s));
  if (o.axes.empty() && !o.fixed.empty()) {  // a single run is a sweep of one
    o.axes.push_back({o.fixed.back().key, {o.fixed.back().value}});
    o.fixed.pop_back();
  }
  // --frames N is --set frames=N, applied first: a swept or fixed frames count wins over it.
  if (a.frames >= 0) o.fixed.insert(o.fixed.begin(), Override{"frames", std::to_string(a.frames)});
  o.out = a.out.empty() ? std::filesystem::path("results/sweep") / std::filesystem::path(a.scene).stem()
                        : std::filesystem::path(a.out);
  if (!a.resume.empty()) {
    if (!a.out.empty() && std::filesystem::path(a.out) != std::filesystem::path(a.resume))
      throw UsageError("--resume " + a.resume + " and --out " + a.out +
                       ": a resumed sweep writes where it began; give one");
    o.out = a.resume;
    o.resume = true;
  }
  if (!a.shard.empty()) lab::parse_shard(a.shard, o);
  o.jobs = a.jobs;
  o.run.single_precision = a.precision == "float";
  o.run.frames_dir = a.frames_out;
  o.run.every = a.every;
  o.run.frame_format = a.format;
  o.force_budget = a.force_budget;
  return o;
}

int sweep_command(const SweepArgs& a) {
  if (lab::mpi_world().rank > 0) {  // another rank of an MPI sweep: rank 0 reports, errors included
    try {
      (void)lab::run_sweep(options_of(a), std::cerr);
    } catch (const InputError&) {
      return 1;
    }
    return stop_requested() ? 128 + stop_requested() : 0;
  }
  if (!a.merge.empty()) {
    if (!a.scene.empty() || !a.set.empty() || !a.shard.empty() || !a.resume.empty())
      throw UsageError("--merge joins finished shard folders: give it only the folders (and --out)");
    const std::filesystem::path out =
        a.out.empty() ? std::filesystem::path(a.merge.front()) : std::filesystem::path(a.out);
    const std::size_t n = lab::merge_sweeps({a.merge.begin(), a.merge.end()}, out, std::cerr);
    std::printf("sweep: %zu run(s) merged\nsummary: %s\n", n, (out / "summary.csv").string().c_str());
    return 0;
  }
  if (a.scene.empty()) throw UsageError("sweep: give a scene (a .toml file or a built-in name), or --merge DIR...");
  const lab::SweepOptions o = options_of(a);
  const auto runs = lab::run_sweep(o, std::cerr);
  int blew = 0, stopped = 0;
  for (const auto& r : runs) {
    blew += r.result.failed ? 1 : 0;
    stopped += r.result.interrupted_by ? 1 : 0;
  }
  std::printf("sweep: %zu run(s), %d blew up, %d interrupted\nsummary: %s\n", runs.size(), blew, stopped,
              (o.out / lab::summary_name(o.shard, o.shards)).string().c_str());
  if (int sig = stop_requested()) return 128 + sig;
  if (blew > 0) {  // the sweep finished, but not every run did: a script must be able to tell
    std::fprintf(stderr, "softlab: %d of %zu run(s) blew up; their rows say where (status blew_up, error)\n", blew,
                 runs.size());
    return 3;
  }
  return 0;
}

}  // namespace

Handler add_sweep(CLI::App& sub) {
  auto a = std::make_shared<SweepArgs>();
  sub.add_option("scene", a->scene, "Scene file (.toml) or built-in scene name (not with --merge)");
  sub.add_option("--set", a->set,
                 "KEY=V1,V2,...: a parameter and its values (repeatable). Keys: " + short_key_names() +
                     ", dotted paths (body.spring.ks, simulation.dt), case=NAME ([case.NAME] of the scene), "
                     "preset=NAME; softlab list --keys lists every key");
  sub.add_option("--fix", a->fixed, "KEY=VALUE applied to every run (repeatable)");
  sub.add_option("--out", a->out, "Output folder (default: results/sweep/SCENE)");
  sub.add_option("--jobs", a->jobs, "Runs at once (0 = one per core)")->check(CLI::NonNegativeNumber);
  sub.add_option("--frames", a->frames, "Frames per run (default: the scene's; --set frames=N)")
      ->check(CLI::NonNegativeNumber);
  add_precision_option(sub, a->precision);
  sub.add_option("--frames-out", a->frames_out, "Folder for mesh frames (one subfolder per run)");
  sub.add_option("--every", a->every, "Write a mesh frame every K frames")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  sub.add_option("--shard", a->shard,
                 "I/N: run only every N-th run from run I (a job array's task; writes summary.shard-I-of-N.csv)");
  sub.add_option("--resume", a->resume,
                 "DIR: finish the sweep in DIR, keeping every complete run and redoing the rest (same scene, --set, "
                 "--shard)");
  sub.add_option("--merge", a->merge,
                 "DIR...: join finished shard folders into one summary.csv (in --out, default "
                 "the first DIR)")
      ->expected(1, -1);
  sub.add_option("--format", a->format, "Mesh frame format: obj, ply, or vtp (ParaView, softlab view)")
      ->capture_default_str()
      ->check(CLI::IsMember({"obj", "ply", "vtp"}));
  sub.add_flag("--force-budget", a->force_budget,
               "Each run's force budget (RUN.budget.csv: each term of eq. 3.1 and the collision response per "
               "frame), each term's share and ms/frame in summary.csv, and a closing per-term summary");
  add_limit_option(sub);
  return [a] { return sweep_command(*a); };
}

}  // namespace softlab::cli
