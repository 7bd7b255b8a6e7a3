// SPDX-License-Identifier: MIT
// Neighbour search with moving points (seed Fig. 4-7 and a scaling series).
//
//   neighbors/BACKEND/points:N/threads:T            build + all-points query per frame
//   neighbors_kdtree_leaf/leaf:L/points:N/threads:2 nanoflann leaf size
//   neighbors_order/grid/order:random|morton/points:N/threads:T
//                                                   does spatially ordered input pay?
//
// About 30 neighbours per point (radius 1, density chosen accordingly); every iteration uses
// the next of several pre-moved frames. Counters: fps (frames per second), pairs per frame,
// mean neighbours per point, memory of the index in bytes, ms_build and ms_query.
#include "bench/bench_points.hpp"
#include "bench/suites.hpp"
#include "neighbors/distance_kernels.hpp"
#include "neighbors/kdtree.hpp"
#include "neighbors/neighbor_search.hpp"
#include "run/search_timing.hpp"
#include "run/thread_limit.hpp"

#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <string>

namespace softlab::bench {
namespace {

void run_search(benchmark::State& state, neighbors::NeighborSearch<double>& search, const MovingPoints& m,
                int threads) {
  const ThreadLimit limit(threads);
  Csr lists;
  // One untimed frame first: page-faults the index, its scratch and the output in.
  search.build(m.frames.back(), m.radius);
  search.query_all(lists);
  std::size_t frame = 0;
  double build_s = 0, query_s = 0;
  for (auto _ : state) {
    const SearchTime t = timed_search<double>(search, m.frames[frame++ % m.frames.size()], m.radius, lists);
    benchmark::DoNotOptimize(lists.items.data());
    build_s += t.build;
    query_s += t.query;
  }
  const double n = static_cast<double>(m.frames[0].size());
  const double it = static_cast<double>(state.iterations());
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(n));
  state.counters["fps"] = benchmark::Counter(it, benchmark::Counter::kIsRate);
  state.counters["pairs"] = static_cast<double>(lists.items.size()) / 2;
  state.counters["mean_neighbors"] = static_cast<double>(lists.items.size()) / n;
  state.counters["memory_bytes"] = static_cast<double>(search.memory_bytes());
  state.counters["ms_build"] = 1e3 * build_s / it;
  state.counters["ms_query"] = 1e3 * query_s / it;
}

std::shared_ptr<const MovingPoints> points_for(std::size_t n) {
  static std::map<std::size_t, std::shared_ptr<const MovingPoints>> cache;
  auto& p = cache[n];
  // 8 distinct moved frames at every size (192 MB at 1,000,000 points): with 3, a repetition of
  // the 1,000,000-point rows met the same frames so often that caches and branch history
  // flattered them.
  if (!p) p = std::make_shared<const MovingPoints>(moving_points(n, 30.0, 8));
  return p;
}

void add(const std::string& name, std::string_view backend, std::size_t n, int threads,
         const neighbors::BackendOptions& options = {}) {
  benchmark::RegisterBenchmark(name.c_str(),
                               [=](benchmark::State& s) {
                                 const auto m = points_for(n);  // built outside the timed loop (and shared)
                                 auto search = neighbors::make_neighbor_search<double>(backend, options);
                                 run_search(s, *search, *m, threads);
                               })
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();
}

}  // namespace

void register_neighbor_benchmarks() {
  // Fig. 4-7: 500 to 6,000 points in steps of 500, every backend.
  for (const neighbors::BackendInfo& info : neighbors::backends())
    for (std::size_t n = 500; n <= 6000; n += 500)
      for (int threads : {1, 2})
        add("neighbors/" + std::string(info.name) + "/points:" + std::to_string(n) +
                "/threads:" + std::to_string(threads),
            info.name, n, threads);
  // Scaling to 1,000,000 points for the backends that can (brute and octomap stop earlier).
  for (const neighbors::BackendInfo& info : neighbors::backends()) {
    const std::size_t largest = info.name == "brute" ? 20000 : info.name == "octomap" ? 100000 : 1000000;
    for (std::size_t n : {20000, 100000, 1000000})
      if (n <= largest)
        for (int threads : {1, 2})
          add("neighbors/" + std::string(info.name) + "/points:" + std::to_string(n) +
                  "/threads:" + std::to_string(threads),
              info.name, n, threads);
  }
  // nanoflann's leaf size.
  for (std::size_t leaf : {4, 8, 10, 16, 32, 64}) {
    neighbors::BackendOptions o;
    o.kdtree_leaf_size = leaf;
    add("neighbors_kdtree_leaf/leaf:" + std::to_string(leaf) + "/points:100000/threads:2", "kdtree", 100000, 2, o);
  }
  // Spatially ordered input (points renumbered along a Morton curve) against random order.
  for (std::size_t n : {6000, 100000, 1000000})
    for (const char* order : {"random", "morton"})
      for (int threads : {1, 2}) {
        const std::string name = "neighbors_order/grid/order:" + std::string(order) + "/points:" + std::to_string(n) +
                                 "/threads:" + std::to_string(threads);
        const bool morton = std::string(order) == "morton";
        benchmark::RegisterBenchmark(name.c_str(),
                                     [=](benchmark::State& s) {
                                       auto m = std::make_shared<MovingPoints>(*points_for(n));
                                       if (morton) {
                                         const auto perm = morton_order(m->frames[0], m->radius);
                                         for (auto& f : m->frames) {
                                           std::vector<Vec3d> sorted(f.size());
                                           for (std::size_t k = 0; k < f.size(); ++k) sorted[k] = f[perm[k]];
                                           f = std::move(sorted);
                                         }
                                       }
                                       auto search = neighbors::make_neighbor_search<double>("grid");
                                       run_search(s, *search, *m, threads);
                                     })
            ->Unit(benchmark::kMillisecond)
            ->UseRealTime();
      }
}

}  // namespace softlab::bench
