// softlab sweep: a scene over the Cartesian product of --set values (lab/sweep.hpp).
#include "commands.hpp"
#include "lab/sweep.hpp"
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
  int every = 100;
  std::string format = "obj";
};

lab::SweepOptions options_of(const SweepArgs& a) {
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
  return o;
}

int sweep_command(const SweepArgs& a) {
  const lab::SweepOptions o = options_of(a);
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

}  // namespace

Handler add_sweep(CLI::App& sub) {
  auto a = std::make_shared<SweepArgs>();
  sub.add_option("scene", a->scene, "Scene file (.toml) or built-in scene name")->required();
  sub.add_option("--set", a->set,
                 "KEY=V1,V2,...: a parameter and its values (repeatable). Keys: " + short_key_names() +
                     ", dotted paths (body.spring.ks, simulation.dt), case=NAME ([case.NAME] of the scene), "
                     "preset=NAME; softlab list --keys lists every key");
  sub.add_option("--fix", a->fixed, "KEY=VALUE applied to every run (repeatable)");
  sub.add_option("--out", a->out, "Output folder (default: results/sweep/SCENE)");
  sub.add_option("--jobs", a->jobs, "Runs at once (0 = one per core)")->check(CLI::NonNegativeNumber);
  sub.add_option("--frames", a->frames, "Frames per run (default: the scene's)");
  add_precision_option(sub, a->precision);
  sub.add_option("--frames-out", a->frames_out, "Folder for mesh frames (one subfolder per run)");
  sub.add_option("--every", a->every, "Write a mesh frame every K frames")->capture_default_str()->check(CLI::PositiveNumber);
  sub.add_option("--format", a->format, "Mesh frame format")->capture_default_str()->check(CLI::IsMember({"obj", "ply"}));
  return [a] { return sweep_command(*a); };
}

}  // namespace softlab::cli
