#include "solver/runner.hpp"

#include "solver/mesh/mesh_io.hpp"
#include "solver/simulation_error.hpp"
#include "solver/stop_signal.hpp"
#include "solver/world.hpp"

#include <tbb/global_control.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iomanip>
#include <memory>
#include <optional>
#include <ostream>
#include <unistd.h>

namespace softlab {

namespace {

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};

void write_row(std::FILE* f, long long frame, const FrameStats& s, const PhaseTimes& t) {
  std::fprintf(f,
               "%lld,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%zu,%.4f,%.4f,%.4f,%.4f,%.4f,"
               "%.4f,%.4f,%.4f,%.6g,%zu,%zu,%.9g,%.9g,%.6g\n",
               frame, s.time, s.kinetic_energy, s.spring_energy, s.enclosed_volume, s.bbox_volume,
               s.center_of_mass.x(), s.center_of_mass.y(), s.center_of_mass.z(), s.lowest,
               s.contacts, 1e3 * t.neighbors, 1e3 * t.spring, 1e3 * t.sph, 1e3 * t.pressure,
               1e3 * t.gravity, 1e3 * t.integrate, 1e3 * t.collide, 1e3 * t.total, s.roughness,
               s.inside_walls, s.leaked, s.gas_n, s.target_volume, s.shape_change);
  std::fflush(f);  // a stopped run keeps every finished row
}

template <class Real>
void write_frames(const World<Real>& world, const RunOptions& o, long long frame) {
  for (std::size_t k = 0; k < world.bodies().size(); ++k) {
    const auto& b = world.bodies()[k];
    std::vector<Vec3d> pts(b.size());
    for (std::size_t i = 0; i < b.size(); ++i) pts[i] = b.x[i].template cast<double>();
    char name[64];
    std::snprintf(name, sizeof name, "frame_%06lld_body%zu.", frame, k);
    const auto path = o.frames_dir / (std::string(name) + o.frame_format);
    if (o.frame_format == "ply") write_ply(path, pts, b.triangles);
    else write_obj(path, pts, b.triangles);
  }
}

std::string json_escape(std::string_view s) {
  std::string out;
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      out += buf;
      continue;
    }
    out += c;
  }
  return out;
}

void write_summary(const std::filesystem::path& file, const Scene& scene, const RunResult& r,
                   std::string_view status) {
  char hash[32];
  std::snprintf(hash, sizeof hash, "%016llx", static_cast<unsigned long long>(r.state_hash));
  std::string s = "{\n";
  s += "  \"scene\": \"" + json_escape(scene.name) + "\",\n";
  s += "  \"status\": \"" + std::string(status) + "\",\n";
  s += "  \"frames_done\": " + std::to_string(r.frames_done) + ",\n";
  s += "  \"frames_requested\": " + std::to_string(r.frames_requested) + ",\n";
  s += "  \"interrupted_by_signal\": " + std::to_string(r.interrupted_by) + ",\n";
  s += "  \"wall_seconds\": " + std::to_string(r.wall_seconds) + ",\n";
  s += "  \"state_hash\": \"" + std::string(hash) + "\",\n";
  s += "  \"error\": \"" + json_escape(r.error) + "\"\n}\n";
  write_file_atomic(file, s);
}

template <class Real>
RunResult run(const Scene& scene, const RunOptions& o, std::ostream& log) {
  RunResult result;
  if (o.stop_on_signal) install_stop_handlers();
  std::optional<tbb::global_control> limit;
  if (o.threads > 0) limit.emplace(tbb::global_control::max_allowed_parallelism, std::size_t(o.threads));
  const int frames = o.frames >= 0 ? o.frames : scene.frames;
  result.frames_requested = frames;

  World<Real> world(scene);
  if (!o.summary.empty()) write_summary(o.summary, scene, result, "running");
  std::unique_ptr<std::FILE, FileCloser> csv;
  if (!o.csv.empty()) {
    if (o.csv.has_parent_path()) std::filesystem::create_directories(o.csv.parent_path());
    csv.reset(std::fopen(o.csv.string().c_str(), "w"));
    if (!csv) throw InputError(o.csv.string() + ": cannot be opened for writing");
    std::fprintf(csv.get(), "%s\n", csv_header().c_str());
    write_row(csv.get(), 0, world.stats(), {});
  }
  RunMeasures& m = result.measures;
  const auto track = [&m](const FrameStats& s, bool first) {
    if (first) {
      m.volume_start = m.volume_min = m.volume_max = s.enclosed_volume;
      m.roughness_start = m.roughness_max = s.roughness;
    }
    m.volume_end = s.enclosed_volume;
    m.volume_min = std::min(m.volume_min, s.enclosed_volume);
    m.volume_max = std::max(m.volume_max, s.enclosed_volume);
    m.roughness_end = s.roughness;
    m.shape_change_end = s.shape_change;
    m.shape_change_max = std::max(m.shape_change_max, s.shape_change);
    m.roughness_max = std::max(m.roughness_max, s.roughness);
    m.lowest_end = s.lowest;
    m.com_y_end = s.center_of_mass.y();
    m.kinetic_end = s.kinetic_energy;
    m.inside_walls_end = s.inside_walls;
    m.inside_walls_max = std::max(m.inside_walls_max, s.inside_walls);
    m.leaked_end = s.leaked;
    m.leaked_max = std::max(m.leaked_max, s.leaked);
  };
  track(world.stats(), true);
  if (!o.frames_dir.empty()) {
    std::filesystem::create_directories(o.frames_dir);
    write_frames(world, o, 0);
  }
  std::size_t points = 0;
  for (const auto& b : world.bodies()) points += b.size();
  log << "softlab: scene '" << scene.name << "': " << world.bodies().size() << " body(ies), "
      << points << " points, " << frames << " frames of " << scene.substeps << " x " << scene.dt
      << " s, integrator " << to_string(scene.integrator) << ", backend " << scene.backend << ", "
      << (o.single_precision ? "float" : "double") << "\n";

  const bool tty = isatty(STDERR_FILENO) != 0;
  const auto start = std::chrono::steady_clock::now();
  auto last_report = start;
  int next_decile = 1;
  for (int frame = 1; frame <= frames; ++frame) {
    if (o.stop_on_signal && stop_requested()) {  // checked between frames: the last one is whole
      result.interrupted_by = stop_requested();
      break;
    }
    try {
      world.advance_frame();
    } catch (const SimulationError& e) {
      result.failed = true;
      result.error = e.what();
      break;
    }
    result.frames_done = frame;
    const FrameStats s = world.stats();
    track(s, false);
    if (csv) write_row(csv.get(), frame, s, world.frame_times());
    if (!o.frames_dir.empty() && o.every > 0 && frame % o.every == 0) write_frames(world, o, frame);
    const auto now = std::chrono::steady_clock::now();
    const double elapsed = std::chrono::duration<double>(now - start).count();
    const bool decile = frame * 10 >= next_decile * frames;
    if (o.progress && ((tty && now - last_report > std::chrono::milliseconds(200)) ||
                       (!tty && decile) || frame == frames)) {
      last_report = now;
      while (frame * 10 >= next_decile * frames && next_decile <= 10) ++next_decile;
      const double eta = elapsed / frame * (frames - frame);
      log << (tty ? "\r" : "") << "frame " << frame << "/" << frames << " (" << (100 * frame / frames)
          << "%)  t=" << std::setprecision(4) << s.time << " s  KE=" << s.kinetic_energy
          << " J  V=" << s.enclosed_volume << " m^3  low=" << s.lowest << " m  "
          << std::setprecision(3) << 1e3 * elapsed / frame << " ms/frame  ETA "
          << std::setprecision(2) << eta << " s" << (tty ? "   " : "\n") << std::flush;
    }
  }
  if (o.progress && tty) log << "\n";
  result.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  result.state_hash = world.state_hash();
  if (csv) {
    if (std::fflush(csv.get()) != 0 || std::ferror(csv.get()))
      throw InputError(o.csv.string() + ": write failed (disk full?)");
    csv.reset();  // closed before the summary says the run is over
  }
  if (!o.summary.empty()) write_summary(o.summary, scene, result, run_status(result));
  return result;
}

}  // namespace

std::string_view run_status(const RunResult& r) {
  if (r.failed) return "blew_up";
  if (r.interrupted_by) return "interrupted";
  return "completed";
}

std::string csv_header() {
  return "frame,time,kinetic_energy,spring_energy,enclosed_volume,bbox_volume,com_x,com_y,com_z,"
         "lowest_y,contacts,ms_neighbors,ms_spring,ms_sph,ms_pressure,ms_gravity,ms_integrate,"
         "ms_collide,ms_step,roughness,inside_walls,leaked,gas_N,target_volume,shape_change";
}

RunResult run_scene(const Scene& scene, const RunOptions& options, std::ostream& log) {
  return options.single_precision ? run<float>(scene, options, log) : run<double>(scene, options, log);
}

}  // namespace softlab
