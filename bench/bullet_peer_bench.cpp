// SPDX-License-Identifier: MIT
// A peer series: the same 1,986-point UV sphere as a pressure soft body in Bullet 3.24's
// btSoftBody, falling onto a static floor, stepped with the same time step beside softlab's
// solver in the same run.
//
//   peer/bullet_softbody/points:1986                          Bullet (single-threaded), float
//   peer/bullet_softbody/points:163842                        the same on the 163,842-point
//                                                             icosphere of the kernels/ rows
//   peer/softlab/springs_pressure_gravity_floor/points:1986/precision:P/threads:T
//   peer/softlab/all_forces/points:1986/precision:P/threads:T  the same plus SPH (grid backend)
//
// Both sides start from the default scene's state and drop onto the floor; the timed steps are
// the first ones after an untimed warm-up, so both time a body in free fall and early contact.
#include "bench/bench_registry.hpp"
#include "bench/bullet_body.hpp"
#include "run/thread_limit.hpp"
#include "solver/mesh/generators.hpp"
#include "solver/scene/scene.hpp"
#include "solver/world/world.hpp"

#include <benchmark/benchmark.h>

#include <cstdint>

namespace softlab::bench {
namespace {

// `mesh` (before the default scene's translation) as a Bullet pressure body of `mass` kg.
void bullet_softbody(benchmark::State& state, Mesh mesh, double mass) {
  const Scene scene = load_scene("default");
  const double dt = scene.dt;
  translate(mesh, scene.bodies[0].translate);
  BulletSoftSphere body(mesh, mass);
  body.step(dt);                       // untimed warm-up step
  for (auto _ : state) body.step(dt);  // one fixed step of dt
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(mesh.points.size()));
  state.counters["points"] = static_cast<double>(mesh.points.size());
  state.counters["steps_per_second"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

template <class Real>
void softlab_sphere(benchmark::State& state, bool sph, int threads) {
  const ThreadLimit limit(threads);
  Scene scene = load_scene("default");
  scene.backend = "grid";
  if (!sph) scene.bodies[0].weights.beta = 0;
  World<Real> world(scene);
  world.step();
  for (auto _ : state) world.step();
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(world.bodies()[0].size()));
  state.counters["points"] = static_cast<double>(world.bodies()[0].size());
  state.counters["steps_per_second"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void register_peer_benchmarks() {
  const double mass = load_scene("default").bodies[0].mass;
  benchmark::RegisterBenchmark("peer/bullet_softbody/points:1986",
                               [mass](benchmark::State& s) { bullet_softbody(s, uv_sphere(32, 63, 0.5), mass); })
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();
  // The icosphere of kernels/springs_pressure_gravity_floor/points:163842 (its mass scaled with
  // the point count, as there), for the ratio at that size.
  benchmark::RegisterBenchmark(
      "peer/bullet_softbody/points:163842",
      [mass](benchmark::State& s) { bullet_softbody(s, icosphere(7, 0.5), mass * 163842.0 / 1986.0); })
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();
  for (bool sph : {false, true})
    for (int threads : {1, 2}) {
      const std::string what = sph ? "all_forces" : "springs_pressure_gravity_floor";
      const std::string suffix = "/threads:" + std::to_string(threads);
      benchmark::RegisterBenchmark(("peer/softlab/" + what + "/points:1986/precision:double" + suffix).c_str(),
                                   [=](benchmark::State& s) { softlab_sphere<double>(s, sph, threads); })
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime();
      benchmark::RegisterBenchmark(("peer/softlab/" + what + "/points:1986/precision:float" + suffix).c_str(),
                                   [=](benchmark::State& s) { softlab_sphere<float>(s, sph, threads); })
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime();
    }
}

const Registrar registrar(register_peer_benchmarks);

}  // namespace
}  // namespace softlab::bench
