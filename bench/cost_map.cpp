// SPDX-License-Identifier: MIT
// softlab_costmap: what one simulated second costs at the accuracy it is simulated with, for
// every integrator at every step it survives, and for Bullet 3's soft body at its own steps.
//
//   softlab_costmap [--quick] [--out DIR]   -> DIR/cost_map.csv (default results/accuracy)
//   softlab_costmap --large [--out DIR]     -> DIR/cost_map_large.csv
//
// Cases: the default sphere (1,986 points, springs, gas, gravity, floor; no SPH), the
// pressurised 162-point blob dropped on a floor, and (not --quick) the wine-glass blob, on 1
// thread; with --large, the sphere's material on the 163,842-point icosphere on 2 threads (see
// large_plan). Each run starts from the scene's rest state and simulates the case's duration;
// its cost is the wall time of its steps per simulated second. Its errors are against the
// engine's own converged run, since Bullet's parameters are not softlab's: on the small cases
// softlab's is RK4 at 1e-4 s, Bullet's its own 1e-4 s run (the file's header names each case's).
//   settled volume   mean V/V0 over the last quarter of the run
//   first contact    the first time the lowest point is within 5 cm of where the engine's floor
//                    holds it (softlab: the floor; Bullet: its collision margin above it, though
//                    its points mostly rest a few cm higher and the column stays empty)
//   bounce           the rise of the centre of mass after its lowest point following contact
//   shape            RMS distance of the centred points from the reference's at 8 fixed times,
//                    over the reference's RMS radius (mean of the 8)
#include "bench/bullet_body.hpp"
#include "core/errors.hpp"
#include "core/files.hpp"
#include "run/csv.hpp"
#include "run/thread_limit.hpp"
#include "solver/integrators/integrator.hpp"
#include "solver/mesh/generators.hpp"
#include "solver/scene/library.hpp"
#include "solver/world/world.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace softlab::bench {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kSamples = 8;

struct Track {
  std::string status = "completed", message;
  long long steps = 0, done = 0;
  double seconds = 0;  // wall time of the steps alone
  double first_contact = kNaN, bounce = kNaN, settled_volume = kNaN, kinetic_end = kNaN;
  std::vector<std::vector<Vec3d>> samples;  // positions at the sample times
};

double volume_of(const std::vector<Vec3d>& points, const std::vector<Triangle>& triangles) {
  return signed_volume(Mesh{points, triangles});
}

// Runs `engine` (step(dt) -> false on a blow-up with its message, positions(), triangles(),
// kinetic(), rest_height()) for `duration` s in steps of dt, recording the measures of the header.
template <class Engine>
Track run(Engine& engine, double dt, double duration) {
  Track t;
  t.steps = std::llround(duration / dt);
  const std::vector<Triangle>& tris = engine.triangles();
  const double v0 = volume_of(engine.positions(), tris);
  const long long every = std::max<long long>(1, std::llround(1e-3 / dt));  // measures every ~1 ms
  std::vector<double> com_y, time;
  double volume_sum = 0;
  long long volume_n = 0;
  int next_sample = 0;
  for (long long k = 1; k <= t.steps; ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    const bool ok = engine.step(dt, t.message);
    t.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!ok) {
      t.status = "blew_up";
      return t;
    }
    t.done = k;
    const double now = static_cast<double>(k) * dt;
    const bool sample = next_sample < kSamples && now >= duration * (next_sample + 1) / kSamples - 0.5 * dt;
    if (k % every != 0 && !sample && k != t.steps) continue;
    const std::vector<Vec3d> x = engine.positions();
    double lowest = std::numeric_limits<double>::infinity(), cy = 0;
    for (const Vec3d& p : x) lowest = std::min(lowest, p.y()), cy += p.y() / static_cast<double>(x.size());
    if (!std::isfinite(lowest)) {
      t.status = "blew_up";
      t.message = "a position is not finite";
      return t;
    }
    if (std::isnan(t.first_contact) && lowest <= engine.rest_height() + 0.05) t.first_contact = now;
    com_y.push_back(cy);
    time.push_back(now);
    if (now >= 0.75 * duration) volume_sum += volume_of(x, tris) / v0, ++volume_n;
    if (sample) t.samples.push_back(x), ++next_sample;
  }
  t.settled_volume = volume_n ? volume_sum / static_cast<double>(volume_n) : kNaN;
  t.kinetic_end = engine.kinetic();
  if (!std::isnan(t.first_contact)) {  // the lowest centre within 0.5 s of contact, then the rise
    std::size_t low = 0;
    bool found = false;
    for (std::size_t i = 0; i < time.size(); ++i)
      if (time[i] >= t.first_contact && time[i] <= t.first_contact + 0.5 && (!found || com_y[i] < com_y[low]))
        low = i, found = true;
    double high = com_y[low];
    for (std::size_t i = low; i < time.size(); ++i) high = std::max(high, com_y[i]);
    t.bounce = high - com_y[low];
  }
  return t;
}

// softlab's side: a World of one body.
struct SoftlabEngine {
  World<double> world;
  std::vector<Triangle> tris;
  explicit SoftlabEngine(const Scene& s) : world(s), tris(world.bodies()[0].user_triangles()) {}
  bool step(double, std::string& message) {
    try {
      world.step();
      return true;
    } catch (const SimulationError& e) {
      message = e.what();
      return false;
    }
  }
  [[nodiscard]] std::vector<Vec3d> positions() const {  // in the mesh's numbering, as Bullet's
    const SoftBody<double>& b = world.bodies()[0];
    return b.in_user_order(b.x);
  }
  [[nodiscard]] const std::vector<Triangle>& triangles() const { return tris; }
  [[nodiscard]] double kinetic() const { return world.stats()[Measure::kinetic_energy]; }
  [[nodiscard]] static double rest_height() { return 0; }  // points rest on the floor
};

#ifdef SOFTLAB_WITH_BULLET
struct BulletEngine {
  BulletSoftSphere body;
  double mass;
  BulletEngine(const Mesh& mesh, double m) : body(mesh, m), mass(m) {}
  bool step(double dt, std::string&) {
    body.step(dt);
    return true;  // blow-ups show as non-finite positions
  }
  [[nodiscard]] std::vector<Vec3d> positions() const { return body.positions(); }
  [[nodiscard]] const std::vector<Triangle>& triangles() const { return body.triangles(); }
  [[nodiscard]] double rest_height() const { return body.margin(); }  // Bullet's points stay above its margin
  [[nodiscard]] double kinetic() const {
    const auto v = body.velocities();
    double e = 0;
    for (const Vec3d& u : v) e += 0.5 * mass / static_cast<double>(v.size()) * u.squaredNorm();
    return e;
  }
};
#endif

struct Scheme {
  std::string integrator;
  int iterations = 0;  // xpbd, fast_mass_spring
  [[nodiscard]] std::string label() const {
    return iterations ? integrator + "_it" + std::to_string(iterations) : integrator;
  }
};

struct Run {
  Scheme scheme;
  double dt;
};

struct CostCase {
  std::string name;
  Scene scene;
  double duration;
  std::vector<Run> runs;       // softlab's
  Run reference;               // softlab's converged run
  std::vector<double> bullet;  // Bullet's steps (the same mesh and mass as a pressure body)
  double bullet_reference;     // Bullet's converged step
};

struct Plan {
  std::string file;
  int threads;
  std::vector<CostCase> cases;
};

// Every integrator at every step of `dts`; xpbd and fast mass-spring at each of `iterations`
// (more than 16 only from 1 ms: many iterations at small steps are off the front).
std::vector<Run> every_scheme(const std::vector<double>& dts, const std::vector<int>& iterations, bool quick) {
  std::vector<Run> out;
  for (const std::string& k : integrator_names()) {
    std::vector<Scheme> variants;
    if (k == "xpbd" || k == "fast_mass_spring")
      for (int it : iterations) variants.push_back({k, it});
    else if (!quick || k == "symplectic_euler" || k == "backward_euler")
      variants.push_back({k, 0});
    for (const Scheme& s : variants)
      for (double dt : dts)
        if (s.iterations <= 16 || dt >= 1e-3) out.push_back({s, dt});
  }
  return out;
}

Plan small_plan(bool quick) {
  const std::vector<double> dts =
      quick ? std::vector<double>{1e-3, 1.0 / 60}
            : std::vector<double>{1e-4, 5e-4, 1e-3, 1.0 / 480, 1.0 / 240, 1.0 / 120, 1.0 / 60, 1.0 / 30};
  const std::vector<Run> runs = every_scheme(dts, quick ? std::vector<int>{4} : std::vector<int>{1, 4, 16, 64}, quick);
  const Run reference{{"rk4"}, quick ? 5e-4 : 1e-4};
  Plan plan{"cost_map.csv", 1, {}};
  Scene sphere = load_scene("default");
  sphere.bodies[0].weights.beta = 0;  // the peers have no SPH
  sphere.backend = "grid";
  plan.cases.push_back({"sphere_floor", sphere, quick ? 0.3 : 4.0, runs, reference, dts, reference.dt});
  Scene blob = one_body_scene(
      "blob_floor", blob_body({.name = "blob", .kd = 0.05, .pressure_n = 5, .weights = {1.0, 0.0, 1.0, 1.0}}));
  blob.bodies[0].translate = {0, 0.6, 0};
  blob.colliders.push_back(ColliderSpec{});
  blob.gravity = {0, -9.81, 0};
  plan.cases.push_back({"blob_floor", blob, quick ? 0.3 : 3.0, runs, reference, {}, 0});
  if (!quick) plan.cases.push_back({"wine_glass", load_scene("wine_glass"), 2.0, runs, reference, {}, 0});
  return plan;
}

// The default scene's material on the 163,842-point icosphere, no SPH, on 2 threads, for one
// simulated second: the large-step schemes at 1/60 s against symplectic Euler at the largest
// step it survives, each against symplectic Euler at 2.5e-4 s; Bullet at 1/60 s against its
// own 1/240 s run (smaller Bullet steps cost minutes here).
Plan large_plan() {
  Plan plan{"cost_map_large.csv", 2, {}};
  Scene s = default_scene_as_icosphere(7);
  s.bodies[0].weights.beta = 0;
  const double h = 1.0 / 60;
  plan.cases.push_back({"icosphere_163842",
                        s,
                        1.0,
                        {{{"symplectic_euler"}, 1e-3},
                         {{"xpbd", 4}, h},
                         {{"xpbd", 16}, h},
                         {{"fast_mass_spring", 4}, h},
                         {{"fast_mass_spring", 16}, h}},
                        {{"symplectic_euler"}, 2.5e-4},
                        {h},
                        1.0 / 240});
  return plan;
}

double shape_error(const Track& t, const Track& ref) {
  if (t.samples.size() != ref.samples.size() || t.samples.empty()) return kNaN;
  double sum = 0;
  for (std::size_t s = 0; s < t.samples.size(); ++s) {
    const auto& a = t.samples[s];
    const auto& b = ref.samples[s];
    if (a.size() != b.size()) return kNaN;
    Vec3d ca = Vec3d::Zero(), cb = Vec3d::Zero();
    for (std::size_t i = 0; i < a.size(); ++i) ca += a[i], cb += b[i];
    ca /= static_cast<double>(a.size());
    cb /= static_cast<double>(b.size());
    double d2 = 0, r2 = 0;
    for (std::size_t i = 0; i < a.size(); ++i)
      d2 += ((a[i] - ca) - (b[i] - cb)).squaredNorm(), r2 += (b[i] - cb).squaredNorm();
    sum += std::sqrt(d2 / r2);
  }
  return sum / static_cast<double>(t.samples.size());
}

struct Row {
  std::string engine, case_name, scheme;
  int iterations;
  double dt;
  Track track;
};

void write(CsvFile& csv, const Row& r, const Track& ref) {
  const Track& t = r.track;
  const bool ran = t.status == "completed";
  const double ms_step = t.done ? 1e3 * t.seconds / static_cast<double>(t.done) : kNaN;
  const auto rel = [&](double a, double b) { return ran ? std::abs(a - b) / std::abs(b) : kNaN; };
  csv.row(join(
      r.engine, r.case_name, r.scheme, std::to_string(r.iterations), num(r.dt), t.status, std::to_string(t.steps),
      std::to_string(t.done), num(ms_step), num(ms_step / r.dt), num(ran ? t.settled_volume : kNaN),
      num(ran ? t.first_contact : kNaN), num(ran ? t.bounce : kNaN), num(ran ? t.kinetic_end : kNaN),
      num(rel(t.settled_volume, ref.settled_volume)), num(ran ? std::abs(t.first_contact - ref.first_contact) : kNaN),
      num(ran ? std::abs(t.bounce - ref.bounce) : kNaN), num(ran ? shape_error(t, ref) : kNaN), csv_quoted(t.message)));
}

int run_map(const Plan& plan, const std::filesystem::path& out) {
  const ThreadLimit limit(plan.threads);
  CsvFile::Context context{{"cost map", "wall ms per simulated second (" + std::to_string(plan.threads) +
                                            (plan.threads == 1 ? " thread" : " threads") +
                                            ") against the error from the engine's own converged run"}};
  for (const CostCase& c : plan.cases)
    context.emplace_back(
        c.name,
        "softlab reference " + c.reference.scheme.label() + " at " + num(c.reference.dt) + " s" +
            (c.bullet.empty() ? std::string() : "; Bullet reference: its own " + num(c.bullet_reference) + " s run"));
  CsvFile csv(files::Output::in(files::Folder::user(out), plan.file),
              "engine,case,scheme,iterations,dt,status,steps,steps_done,ms_per_step,ms_per_simulated_second,"
              "settled_volume_rel,first_contact_s,bounce_m,kinetic_end_j,err_settled_volume,err_first_contact_s,"
              "err_bounce_m,err_shape_rms,message",
              context);
  const auto report = [](const Row& r) {
    std::printf("  %-7s %-22s dt %-9.3g %-9s V %-8.4g %.3f ms/step\n", r.engine.c_str(), r.scheme.c_str(), r.dt,
                r.track.status.c_str(), r.track.settled_volume,
                r.track.done ? 1e3 * r.track.seconds / double(r.track.done) : 0.0);
    std::fflush(stdout);
  };
  for (const CostCase& c : plan.cases) {
    std::cout << "cost map: case " << c.name << " (" << c.duration << " s simulated)\n" << std::flush;
    const auto softlab_run = [&](const Scheme& s, double dt) {
      Scene scene = c.scene;
      scene.integrator = s.integrator;
      if (s.iterations) scene.iterations = s.iterations;
      scene.dt = dt;
      scene.max_speed = 50;
      SoftlabEngine e(scene);
      return run(e, dt, c.duration);
    };
    const Track ref = softlab_run(c.reference.scheme, c.reference.dt);
    for (const Run& planned : c.runs) {
      const Row r{"softlab",
                  c.name,
                  planned.scheme.label(),
                  planned.scheme.iterations,
                  planned.dt,
                  softlab_run(planned.scheme, planned.dt)};
      write(csv, r, ref);
      report(r);
    }
#ifdef SOFTLAB_WITH_BULLET
    if (!c.bullet.empty()) {
      const BodySpec& b = c.scene.bodies[0];
      const Mesh mesh = build_mesh(b.mesh, b.scale, b.translate);
      const auto bullet_run = [&](double dt) {
        BulletEngine e(mesh, b.mass);
        return run(e, dt, c.duration);
      };
      const Track bref = bullet_run(c.bullet_reference);
      for (double dt : c.bullet) {
        const Row r{"bullet", c.name, "bullet_softbody", 0, dt, bullet_run(dt)};
        write(csv, r, bref);
        report(r);
      }
    }
#endif
  }
  std::cout << "cost map: -> " << (out / plan.file).string() << "\n";
  return 0;
}

}  // namespace
}  // namespace softlab::bench

int main(int argc, char** argv) {
  bool quick = false, large = false;
  std::filesystem::path out = "results/accuracy";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--quick")
      quick = true;
    else if (a == "--large")
      large = true;
    else if (a == "--out" && i + 1 < argc)
      out = argv[++i];
    else {
      std::cerr << "usage: softlab_costmap [--quick | --large] [--out DIR]\n";
      return 2;
    }
  }
  try {
    return softlab::bench::run_map(large ? softlab::bench::large_plan() : softlab::bench::small_plan(quick), out);
  } catch (const std::exception& e) {
    std::cerr << "softlab_costmap: " << e.what() << "\n";
    return 1;
  }
}
