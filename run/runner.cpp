// SPDX-License-Identifier: MIT
#include "run/runner.hpp"

#include "core/activity.hpp"
#include "run/budget_table.hpp"
#include "run/csv.hpp"
#include "run/run_loop.hpp"
#include "run/run_summary.hpp"
#include "run/stop_signal.hpp"
#include "run/thread_limit.hpp"
#include "run/vtk_frames.hpp"
#include "solver/mesh/mesh_io.hpp"

#include <unistd.h>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <map>
#include <memory>
#include <optional>
#include <ostream>

namespace softlab::inline run {

namespace {

// One output of a run: told of the start (frame 0), of every finished frame with its measures
// (computed once per frame for every sink), and of the end.
template <class Real>
class FrameSink {
 public:
  virtual ~FrameSink() = default;
  virtual void start(const World<Real>&, const FrameStats&) {}
  virtual void frame(const World<Real>& world, int frame, const FrameStats& s) = 0;
  virtual void finish(const World<Real>&, const RunResult&) {}
};

template <class Real>
class CsvSink final : public FrameSink<Real> {
 public:
  explicit CsvSink(const files::Output& file) : csv_(file, frame_csv_header()) {}
  void start(const World<Real>&, const FrameStats& s) override { csv_.row(frame_csv_row(0, s, {})); }
  void frame(const World<Real>& w, int frame, const FrameStats& s) override {
    csv_.row(frame_csv_row(frame, s, w.frame_times()));
  }
  void finish(const World<Real>&, const RunResult&) override { csv_.close(); }  // before the summary says "done"

 private:
  CsvFile csv_;
};

template <class Real>
class MeshFrameSink final : public FrameSink<Real> {
 public:
  MeshFrameSink(const RunOptions& o, const ForceBudget<Real>* budget) : o_(o), budget_(budget) {}
  void start(const World<Real>& w, const FrameStats&) override {
    const auto& dir = o_.frames_dir;
    folder_.emplace(o_.owned_outputs ? files::Folder::user(dir.parent_path()).sub(dir.filename().string())
                                     : files::Folder::user(dir));
    if (o_.frame_format == "vtp") vtk_.emplace(*folder_, w, o_.csv, o_.every);
    write(w, 0);
  }
  void frame(const World<Real>& w, int frame, const FrameStats&) override {
    if (o_.every > 0 && frame % o_.every == 0) write(w, frame);
  }

 private:
  void write(const World<Real>& world, long long frame) {
    if (vtk_) return vtk_->write(world, frame, budget_);
    for (std::size_t k = 0; k < world.bodies().size(); ++k) {
      const auto& b = world.bodies()[k];
      std::vector<Vec3d> pts(b.size());  // in the user's numbering, as the mesh was given
      for (std::size_t i = 0; i < b.size(); ++i) pts[b.user_point(i)] = b.x[i].template cast<double>();
      char name[64];
      std::snprintf(name, sizeof name, "frame_%06lld_body%zu.", frame, k);
      const auto file = files::Output::in(*folder_, std::string(name) + o_.frame_format);
      if (o_.frame_format == "ply")
        write_ply(file, pts, b.user_triangles());
      else
        write_obj(file, pts, b.user_triangles());
    }
  }
  const RunOptions& o_;
  const ForceBudget<Real>* budget_;
  std::optional<files::Folder> folder_;
  std::optional<VtkSeries<Real>> vtk_;
};

// The progress line: rewritten in place on a terminal, one line per tenth of the run otherwise.
template <class Real>
class ProgressSink final : public FrameSink<Real> {
 public:
  ProgressSink(std::ostream& log, int frames) : log_(log), frames_(frames), tty_(isatty(STDERR_FILENO) != 0) {}
  void start(const World<Real>&, const FrameStats&) override { start_ = last_ = std::chrono::steady_clock::now(); }
  void frame(const World<Real>&, int frame, const FrameStats& s) override {
    const auto now = std::chrono::steady_clock::now();
    const bool decile = frame * 10 >= next_decile_ * frames_;
    if (!((tty_ && now - last_ > std::chrono::milliseconds(200)) || (!tty_ && decile) || frame == frames_)) return;
    last_ = now;
    while (frame * 10 >= next_decile_ * frames_ && next_decile_ <= 10) ++next_decile_;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    log_ << (tty_ ? "\r" : "") << "frame " << frame << "/" << frames_ << " (" << (100 * frame / frames_)
         << "%)  t=" << std::setprecision(4) << s[Measure::time] << " s  KE=" << s[Measure::kinetic_energy]
         << " J  V=" << s[Measure::enclosed_volume] << " m^3  low=" << s[Measure::lowest_y] << " m  "
         << std::setprecision(3) << 1e3 * elapsed / frame << " ms/frame  ETA " << std::setprecision(2)
         << elapsed / frame * (frames_ - frame) << " s" << (tty_ ? "   " : "\n") << std::flush;
  }
  void finish(const World<Real>&, const RunResult&) override {
    if (tty_) log_ << "\n";
  }

 private:
  std::ostream& log_;
  int frames_;
  bool tty_;
  int next_decile_ = 1;
  std::chrono::steady_clock::time_point start_, last_;
};

template <class Real>
class SummarySink final : public FrameSink<Real> {
 public:
  SummarySink(files::Output file, const Scene& scene, const RunResult& r) : file_(std::move(file)), scene_(scene) {
    write_run_summary(file_, scene_, r, "running");
  }
  void frame(const World<Real>&, int, const FrameStats&) override {}
  void finish(const World<Real>&, const RunResult& r) override { write_run_summary(file_, scene_, r, run_status(r)); }

 private:
  files::Output file_;
  const Scene& scene_;
};

template <class Real>
void describe(std::ostream& log, const Scene& scene, const World<Real>& world, int frames, bool single) {
  std::size_t points = 0;
  for (const auto& b : world.bodies()) points += b.size();
  log << "softlab: scene '" << scene.name << "': " << world.bodies().size() << " body(ies), " << points << " points, "
      << frames << " frames of " << scene.substeps << " x " << scene.dt << " s, integrator " << scene.integrator
      << ", backend " << scene.backend << ", " << (single ? "float" : "double") << "\n";
  std::map<std::string, std::size_t> sharing;  // copies of a body (a lattice) share one report
  for (const auto& b : world.bodies())
    if (b.settings->mesh.points) ++sharing[describe(b.settings->mesh, "  ")];
  for (const auto& b : world.bodies()) {  // solver/mesh/mesh_report.hpp
    if (!b.settings->mesh.points) continue;
    const auto it = sharing.find(describe(b.settings->mesh, "  "));
    if (it->second == 0) continue;
    log << "softlab: body '" << b.spec().name << "' mesh ("
        << (b.spec().mesh.file.empty() ? "generator " + b.spec().mesh.generator : b.spec().mesh.file.string())
        << (it->second > 1 ? "; the same for " + std::to_string(it->second - 1) + " more body(ies)" : "") << "):\n"
        << it->first;
    it->second = 0;
  }
  for (const auto& b : world.bodies())  // solver/forces/fluid_strength.hpp
    if (b.spec().weights.beta > 0)
      log << "softlab: body '" << b.spec().name << "': fluid strength S = " << b.fluid_strength()
          << " (k = " << b.spec().sph_k << (b.spec().sph_strength ? ", from the scene's S" : "")
          << "); weighted fluid/body " << b.spec().weights.beta * b.fluid_strength() / b.spec().weights.alpha
          << " at beta/alpha = " << b.spec().weights.beta / b.spec().weights.alpha << "\n";
}

// Where an output path of the options goes (RunOptions::owned_outputs).
files::Output output_of(const RunOptions& o, const std::filesystem::path& p) {
  if (!o.owned_outputs) return files::Output::user(p);
  return files::Output::in(files::Folder::user(p.parent_path()), p.filename().string());
}

void check_outputs(const Scene& scene, const RunOptions& o) {
  files::IoPlan plan;
  for (const auto& [file, what] : scene_inputs(scene)) plan.input(file, what);
  plan.output(o.csv, "the CSV");
  plan.output(o.summary, "the summary");
  plan.output(o.force_budget, "the force budget");
  plan.check();
}

template <class Real>
RunResult run(const Scene& scene, const RunOptions& o, std::ostream& log) {
  RunResult result;
  if (o.stop_on_signal) install_stop_handlers();
  const ThreadLimit limit(o.threads);
  const int frames = o.frames >= 0 ? o.frames : scene.frames;
  result.frames_requested = frames;

  World<Real> world(scene);
  const FrameStats initial = world.stats();
  require_finite(initial, 0);               // a scene whose start overflows writes nothing
  std::optional<ForceBudget<Real>> budget;  // measured before the sinks see a frame
  std::optional<BudgetTable> budget_table;
  if (!o.force_budget.empty()) {
    budget.emplace(world);
    budget_table.emplace(output_of(o, o.force_budget));
    budget->measure(world);
    budget_table->add(world, *budget, 0, PhaseTimes{});
  }
  std::vector<std::unique_ptr<FrameSink<Real>>> sinks;  // in the order they are told of a frame
  if (!o.summary.empty()) sinks.push_back(std::make_unique<SummarySink<Real>>(output_of(o, o.summary), scene, result));
  if (!o.csv.empty()) sinks.push_back(std::make_unique<CsvSink<Real>>(output_of(o, o.csv)));
  if (!o.frames_dir.empty()) sinks.push_back(std::make_unique<MeshFrameSink<Real>>(o, budget ? &*budget : nullptr));
  if (o.progress) sinks.push_back(std::make_unique<ProgressSink<Real>>(log, frames));
  for (const auto& b : world.bodies())
    if (b.spec().weights.beta > 0) result.fluid.push_back({b.spec().name, b.fluid_strength(), b.spec().sph_k});
  for (const auto& b : world.bodies())
    if (b.settings->mesh.points) result.meshes.emplace_back(b.spec().name, b.settings->mesh);
  for (auto& s : sinks) s->start(world, initial);
  result.measures.add(initial);
  describe(log, scene, world, frames, o.single_precision);

  const Activity doing("running scene '" + scene.name + "'");
  const LoopOutcome loop = run_loop(world, frames, Advance::frame, o.stop_on_signal, [&](long long frame) {
    if (budget) {
      budget->measure(world);
      budget_table->add(world, *budget, frame, world.frame_times());
    }
    const FrameStats s = world.stats();
    require_finite(s, frame);
    result.measures.add(s);
    for (auto& sink : sinks) sink->frame(world, static_cast<int>(frame), s);
  });
  result.frames_done = static_cast<int>(loop.done);
  result.failed = loop.blew_up;
  result.error = loop.error;
  result.interrupted_by = loop.interrupted_by;
  result.wall_seconds = loop.seconds;
  result.state_hash = world.state_hash();
  if (budget_table) {
    budget_table->close();
    result.force_budget = budget_table->summary();
    result.budget_share = budget_table->shares();
    result.budget_ms = budget_table->ms_per_frame();
  }
  // The summary goes last: the CSV is closed before it says the run is over.
  for (auto it = sinks.rbegin(); it != sinks.rend(); ++it) (*it)->finish(world, result);
  return result;
}

}  // namespace

std::string_view run_status(const RunResult& r) { return status_name(r.failed, r.interrupted_by); }

std::vector<std::pair<std::filesystem::path, std::string>> scene_inputs(const Scene& scene) {
  std::vector<std::pair<std::filesystem::path, std::string>> in;
  if (!scene.source.empty()) in.emplace_back(scene.source, "the scene file");
  for (const BodySpec& b : scene.bodies)
    if (!b.mesh.file.empty()) in.emplace_back(b.mesh.file, "the mesh of body '" + b.name + "'");
  for (const ColliderSpec& c : scene.colliders)
    if (!c.file.empty()) in.emplace_back(c.file, "the mesh of collider '" + c.name + "'");
  return in;
}

RunResult run_scene(const Scene& scene, const RunOptions& options, std::ostream& log) {
  check_outputs(scene, options);
  return options.single_precision ? run<float>(scene, options, log) : run<double>(scene, options, log);
}

}  // namespace softlab::run
