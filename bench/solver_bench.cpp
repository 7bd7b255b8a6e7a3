// SPDX-License-Identifier: MIT
// The solver's step: per built-in scene and backend, per sphere size, per integrator.
//
//   solver/SCENE/BACKEND/threads:T              the default scene with every backend, the other
//                                               built-in scenes with grid
//   space_blobs/blobs:N/threads:T               N breathing 162-point blobs with contacts through
//                                               the dynamic grid (seed 5.2): how many fit in 16.6 ms.
//                                               Every repetition times the same 50 steps (t = 0.3 s
//                                               to 0.35 s, the lower blobs landed and touching) from
//                                               the same start; counter contacts_per_step
//   solver_size/points:N/threads:T              an icosphere of 162 to 2,621,442 points, every force on (grid)
//   integrator/NAME/points:1986/threads:2       cost per step of each scheme, default scene: every
//                                               repetition times the same 100 steps from the start
//                                               (forward Euler, unstable at the scene's dt, leaves
//                                               max_speed near step 200)
//   large_step/NAME/points:163842/threads:T     xpbd and fast_mass_spring at 1/60 s, symplectic
//                                               Euler at 1 ms, on the icosphere without SPH
//
// Counters: points, and the mean wall time of each phase (ms_neighbors, ms_spring, ms_sph,
// ms_pressure, ms_gravity, ms_integrate, ms_collide).
#include "bench/suites.hpp"
#include "neighbors/neighbor_search.hpp"
#include "run/thread_limit.hpp"
#include "solver/scene/builtin_scenes.hpp"
#include "solver/scene/library.hpp"
#include "solver/scene/scene.hpp"
#include "solver/world/world.hpp"

#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <string>
#include <utility>

namespace softlab::bench {
namespace {

void step_scene(benchmark::State& state, const Scene& scene, int threads) {
  const ThreadLimit limit(threads);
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
  for (std::size_t p = 0; p < kPhaseCount; ++p)  // the step's own total is the benchmark's time
    if (static_cast<Phase>(p) != Phase::step)
      state.counters["ms_" + std::string(kPhaseNames[p])] = 1e3 * sum.seconds[p] / n;
}

// The space blobs over a fixed stretch of simulated time: built and advanced to t = 0.3 s
// untimed, then exactly kBlobSteps timed steps (the benchmark's iteration count is fixed), so
// every repetition and every run measures the same steps with the same contacts.
constexpr int kBlobWarmup = 300, kBlobSteps = 50;

void blob_stretch(benchmark::State& state, const Scene& scene, int threads) {
  const ThreadLimit limit(threads);
  World<double> world(scene);
  for (int k = 0; k < kBlobWarmup; ++k) world.step();
  std::size_t points = 0;
  for (const auto& b : world.bodies()) points += b.size();
  double contacts = 0;
  PhaseTimes sum;
  for (auto _ : state) {
    world.step();
    contacts += static_cast<double>(world.contacts());
    sum += world.step_times();
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["points"] = static_cast<double>(points);
  state.counters["contacts_per_step"] = contacts / n;
  state.counters["ms_collide"] = 1e3 * sum[Phase::collide] / n;
}

benchmark::internal::Benchmark* add(const std::string& name, std::shared_ptr<const Scene> scene, int threads) {
  return benchmark::RegisterBenchmark(name.c_str(),
                                      [scene, threads](benchmark::State& s) { step_scene(s, *scene, threads); })
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();
}

constexpr int kIntegratorSteps = 100;

}  // namespace

void register_solver_benchmarks() {
  for (const BuiltinScene& b : builtin_scenes())
    for (const neighbors::BackendInfo& info : neighbors::backends()) {
      if (b.name != "default" && info.name != "grid") continue;  // the backend comparison: default
      auto scene = std::make_shared<Scene>(load_scene(b.name));
      scene->backend = std::string(info.name);
      for (int threads : {1, 2})
        add("solver/" + std::string(b.name) + "/" + std::string(info.name) + "/threads:" + std::to_string(threads),
            scene, threads);
    }
  for (int s : {2, 4, 5, 6, 7, 8, 9}) {  // 162, 2,562, 10,242, 40,962, 163,842, 655,362, 2,621,442 points
    const long n = 10L * (1L << (2 * s)) + 2;
    for (int threads : {1, 2})
      add("solver_size/points:" + std::to_string(n) + "/threads:" + std::to_string(threads),
          std::make_shared<const Scene>(default_scene_as_icosphere(s)), threads);
  }
  for (int n : {16, 32, 64, 128, 256, 512, 1024, 2048})
    for (int threads : {1, 2})
      benchmark::RegisterBenchmark(
          ("space_blobs/blobs:" + std::to_string(n) + "/threads:" + std::to_string(threads)).c_str(),
          [scene = std::make_shared<const Scene>(space_blobs_scene(n)), threads](benchmark::State& s) {
            blob_stretch(s, *scene, threads);
          })
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime()
          ->Iterations(kBlobSteps);
  for (const IntegratorInfo& integrator : integrators()) {
    auto scene = std::make_shared<Scene>(load_scene("default"));
    scene->backend = "grid";
    scene->integrator = integrator.name;
    add("integrator/" + std::string(integrator.name) + "/points:1986/threads:2", scene, 2)
        ->Iterations(kIntegratorSteps);
  }
  // The large-step schemes where they pay: the 163,842-point icosphere without SPH at 1/60 s
  // (their default 4 iterations), beside symplectic Euler at the 1 ms step it survives there.
  for (const auto& [name, dt] :
       {std::pair<const char*, double>{"symplectic_euler", 1e-3}, {"xpbd", 1.0 / 60}, {"fast_mass_spring", 1.0 / 60}}) {
    auto scene = std::make_shared<Scene>(default_scene_as_icosphere(7));
    scene->bodies[0].weights.beta = 0;
    scene->integrator = name;
    scene->dt = dt;
    for (int threads : {1, 2})
      add("large_step/" + std::string(name) + "/points:163842/threads:" + std::to_string(threads), scene, threads);
  }
}

}  // namespace softlab::bench
