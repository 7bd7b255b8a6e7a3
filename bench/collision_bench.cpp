// SPDX-License-Identifier: MIT
// The seed's collision-grid experiment (Table 4-1, Figs. 4-8 to 4-11): 1,000 / 3,000 / 5,000 /
// 7,000 points moving randomly in a 200³ box, pairs closer than a threshold found with the
// dynamic grid at a fixed cell edge of 5 … 30, and with the NP = ∛Nn rule.
//
//   collision_grid/cell:C/points:N        fixed cell edge C
//   collision_grid/np_rule/points:N       cell = extent / ∛N (about one point per cell)
//
// Counters: fps, cells in the grid, density (points per cell, the seed's measure), occupied
// (points per non-empty cell), pairs per frame.
#include "bench/bench_points.hpp"
#include "bench/suites.hpp"
#include "neighbors/dynamic_grid.hpp"
#include "run/thread_limit.hpp"

#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <string>

namespace softlab::bench {
namespace {

constexpr double kBox = 200.0;
constexpr double kThreshold = 1.0;  // two points of radius 0.5 collide
constexpr int kThreads = 2;

std::shared_ptr<const std::vector<std::vector<Vec3d>>> box_points(std::size_t n) {
  static std::map<std::size_t, std::shared_ptr<const std::vector<std::vector<Vec3d>>>> cache;
  auto& p = cache[n];
  if (!p) p = std::make_shared<const std::vector<std::vector<Vec3d>>>(moving_box_points(n, kBox, 2.0, 16));
  return p;
}

void run_collision(benchmark::State& state, std::size_t n, double cell) {
  const ThreadLimit limit(kThreads);
  const auto frames = box_points(n);
  neighbors::DynamicGrid<double> grid(neighbors::BackendOptions{.dynamic_cell_size = cell});
  std::vector<neighbors::PointPair> pairs;
  grid.build(frames->back(), kThreshold);  // untimed warm-up frame
  grid.query_pairs(kThreshold, pairs);
  std::size_t frame = 0;
  double pair_sum = 0;
  for (auto _ : state) {
    grid.build((*frames)[frame++ % frames->size()], kThreshold);  // one box over all points, per frame
    grid.query_pairs(kThreshold, pairs);
    benchmark::DoNotOptimize(pairs.data());
    pair_sum += static_cast<double>(pairs.size());
  }
  const double it = static_cast<double>(state.iterations());
  const auto& d = grid.cells().dims();
  const double cells = static_cast<double>(d[0] * d[1] * d[2]);
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(n));
  state.counters["fps"] = benchmark::Counter(it, benchmark::Counter::kIsRate);
  state.counters["cells"] = cells;
  state.counters["cell_size"] = grid.cell_size().x();
  state.counters["density"] = static_cast<double>(n) / cells;
  state.counters["occupied"] = static_cast<double>(n) / static_cast<double>(grid.cells().occupied_cells());
  state.counters["pairs"] = pair_sum / it;
}

}  // namespace

void register_collision_benchmarks() {
  for (std::size_t n : {1000, 3000, 5000, 7000}) {
    for (int cell = 5; cell <= 30; ++cell)
      benchmark::RegisterBenchmark(
          ("collision_grid/cell:" + std::to_string(cell) + "/points:" + std::to_string(n)).c_str(),
          [n, cell](benchmark::State& s) { run_collision(s, n, cell); })
          ->Unit(benchmark::kMicrosecond)
          ->UseRealTime();
    benchmark::RegisterBenchmark(("collision_grid/np_rule/points:" + std::to_string(n)).c_str(),
                                 [n](benchmark::State& s) { run_collision(s, n, 0.0); })
        ->Unit(benchmark::kMicrosecond)
        ->UseRealTime();
  }
}

}  // namespace softlab::bench
