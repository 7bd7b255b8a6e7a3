// The solver's step: per built-in scene and backend, per sphere size, per integrator.
//
//   solver/SCENE/BACKEND/threads:T              the default scene with every backend, the other
//                                               built-in scenes with grid
//   space_blobs/blobs:N/threads:T               N breathing 162-point blobs with contacts through
//                                               the dynamic grid (seed 5.2): how many fit in 16.6 ms
//   solver_size/points:N/threads:T              an icosphere of 162 to 2,621,442 points, every force on (grid)
//   integrator/NAME/points:1986/threads:2       cost per step of each scheme, default scene
//
// Counters: points, and the mean wall time of each phase (ms_neighbors, ms_spring, ms_sph,
// ms_pressure, ms_gravity, ms_integrate, ms_collide).
#include "bench/bench_registry.hpp"
#include "neighbors/neighbor_search.hpp"
#include "solver/scene/builtin_scenes.hpp"
#include "solver/scene/scene.hpp"
#include "solver/world.hpp"

#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <cmath>
#include <memory>
#include <string>

namespace softlab::bench {
namespace {

void step_scene(benchmark::State& state, const Scene& scene, int threads) {
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
  World<double> world(scene);  // built outside the timed loop
  world.step();                // and one untimed step to warm caches and allocations
  std::size_t points = 0;
  for (const auto& b : world.bodies()) points += b.size();
  PhaseTimes sum;
  for (auto _ : state) {
    world.step();
    sum += world.step_times();
  }
  const double n = static_cast<double>(state.iterations());
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(points));
  state.counters["points"] = static_cast<double>(points);
  state.counters["ms_neighbors"] = 1e3 * sum.neighbors / n;
  state.counters["ms_spring"] = 1e3 * sum.spring / n;
  state.counters["ms_sph"] = 1e3 * sum.sph / n;
  state.counters["ms_pressure"] = 1e3 * sum.pressure / n;
  state.counters["ms_gravity"] = 1e3 * sum.gravity / n;
  state.counters["ms_integrate"] = 1e3 * sum.integrate / n;
  state.counters["ms_collide"] = 1e3 * sum.collide / n;
}

void add(const std::string& name, std::shared_ptr<const Scene> scene, int threads) {
  benchmark::RegisterBenchmark(name.c_str(), [scene, threads](benchmark::State& s) {
    step_scene(s, *scene, threads);
  })->Unit(benchmark::kMillisecond)->UseRealTime();
}

// The default scene's body as an icosphere of 10·4^s + 2 points (uniform valence, so one time
// step suits every size; a UV sphere's pole has one spring per segment and gets stiffer as it
// grows), with the same mass per point and h scaled with the point spacing so every size has
// about the same number of SPH neighbours.
std::shared_ptr<const Scene> sphere_of(int subdivisions) {
  Scene s = load_scene("default");
  s.backend = "grid";
  BodySpec& b = s.bodies[0];
  b.mesh.generator = "icosphere";
  b.mesh.subdivisions = subdivisions;
  const double n = 10.0 * std::pow(4.0, subdivisions) + 2;
  b.sph_h *= std::sqrt(1986.0 / n);
  b.mass *= n / 1986.0;
  return std::make_shared<const Scene>(s);
}

// The space-blobs scene with n blobs on a cubic lattice (0.3 m apart) in a box that fits them.
std::shared_ptr<const Scene> blobs(int n) {
  Scene s = load_scene("space_blobs");
  const BodySpec blob = s.bodies.front();
  const int side = static_cast<int>(std::ceil(std::cbrt(static_cast<double>(n))));
  const double half = 0.15 * side + 0.1;
  s.bodies.clear();
  for (int k = 0; k < n; ++k) {
    BodySpec b = blob;
    b.name = "blob_" + std::to_string(k);
    b.translate = Vec3d(-0.15 * (side - 1) + 0.3 * (k % side), 0.15 + 0.3 * ((k / side) % side),
                        -0.15 * (side - 1) + 0.3 * (k / (side * side)));
    s.bodies.push_back(b);
  }
  for (ColliderSpec& c : s.colliders)  // the walls move out to the lattice
    if (c.kind == ColliderSpec::Kind::plane && c.normal.y() == 0) c.point = -half * c.normal;
  return std::make_shared<const Scene>(s);
}

void register_solver_benchmarks() {
  for (const BuiltinScene& b : builtin_scenes())
    for (std::string_view backend : neighbors::backend_names()) {
      if (b.name != "default" && backend != "grid") continue;  // the backend comparison: default
      auto scene = std::make_shared<Scene>(load_scene(b.name));
      scene->backend = std::string(backend);
      for (int threads : {1, 2})
        add("solver/" + std::string(b.name) + "/" + std::string(backend) + "/threads:" + std::to_string(threads),
            scene, threads);
    }
  for (int s : {2, 4, 5, 6, 7, 8, 9}) {  // 162, 2,562, 10,242, 40,962, 163,842, 655,362, 2,621,442 points
    const long n = 10L * (1L << (2 * s)) + 2;
    for (int threads : {1, 2})
      add("solver_size/points:" + std::to_string(n) + "/threads:" + std::to_string(threads), sphere_of(s), threads);
  }
  for (int n : {16, 32, 64, 128, 256, 512, 1024, 2048})
    for (int threads : {1, 2})
      add("space_blobs/blobs:" + std::to_string(n) + "/threads:" + std::to_string(threads), blobs(n), threads);
  for (IntegratorKind kind : all_integrators()) {
    auto scene = std::make_shared<Scene>(load_scene("default"));
    scene->backend = "grid";
    scene->integrator = kind;
    add("integrator/" + std::string(to_string(kind)) + "/points:1986/threads:2", scene, 2);
  }
}

const Registrar registrar(register_solver_benchmarks);

}  // namespace
}  // namespace softlab::bench
