// Solver step time per scene and thread count: solver/SCENE/BACKEND/threads:T.
#include "bench/bench_registry.hpp"
#include "neighbors/neighbor_search.hpp"
#include "solver/scene/builtin_scenes.hpp"
#include "solver/scene/scene.hpp"
#include "solver/world.hpp"

#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <memory>
#include <string>

namespace {

using namespace softlab;

void step_scene(benchmark::State& state, const Scene& scene, int threads) {
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
  World<double> world(scene);  // built outside the timed loop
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
  state.counters["ms_integrate"] = 1e3 * sum.integrate / n;
  state.counters["ms_collide"] = 1e3 * sum.collide / n;
}

void register_solver_benchmarks() {
  for (const BuiltinScene& b : builtin_scenes()) {
    for (std::string_view backend : neighbors::backend_names()) {
      auto scene = std::make_shared<Scene>(load_scene(b.name));
      scene->backend = std::string(backend);
      for (int threads : {1, 2}) {
        const std::string name = "solver/" + std::string(b.name) + "/" + std::string(backend) +
                                 "/threads:" + std::to_string(threads);
        benchmark::RegisterBenchmark(name.c_str(), [scene, threads](benchmark::State& s) {
          step_scene(s, *scene, threads);
        })->Unit(benchmark::kMillisecond)->UseRealTime();
      }
    }
  }
}

const softlab::bench::Registrar registrar(register_solver_benchmarks);

}  // namespace
