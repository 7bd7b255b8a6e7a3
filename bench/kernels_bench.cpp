// SPDX-License-Identifier: MIT
// The solver's kernels against the machine's own roofline, in one run.
//
//   roofline/stream_triad/doubles:N/threads:T   a[i] = b[i] + s c[i] over three arrays of N
//                                               doubles (McCalpin's STREAM triad): the memory
//                                               bandwidth this machine reaches, counter GBps
//   kernels/springs_pressure_gravity_floor/points:N/threads:T
//                                               the no-SPH step of an icosphere body (default
//                                               scene's material), as the Bullet/Jolt peers run it:
//                                               in free fall towards the floor, the same 200 steps
//                                               over and over (below)
//   kernels_scalar/...                          the same with the kernels' scalar twins, in a
//                                               build with AVX-512 paths: what those paths gain
//
// Every run times the same stretch of motion: after the warm-up the body is put back where it was
// every kWindow steps (untimed). Without it a run's work would depend on its length: a
// 40,962-point body ran 8 times as many steps on 2 threads as on 1, long enough to land, and met
// the floor at 20 times as many points per step.
//
// Kernel counters: the mean ms of each phase; ms_untimed, the step less its phases (what no timer
// holds); and spring_GBps / pressure_GBps / integrate_GBps: the bytes each phase must touch at
// the least (below), divided by its time. Divide by the triad's GBps at the same thread count for
// the fraction of the roofline the phase reaches.
//
//   spring:    x, v (read), f (read + write), per edge its two endpoints and rest length, per
//              point its incident-spring list (CSR offsets + items)
//   pressure:  x (read), per triangle its three corners (the enclosed-volume sum comes from the
//              same pass)
//   integrate: x, v (read + write), f (read + write) and, for the pressure's per-point gather
//              that rides in this pass, per point its incident-triangle list
// The symplectic Euler step of these scenes has one pass over the points, and an icosphere has
// no caps, so the pressure's gather is inside integrate (World::step; solver/kernels/phase_times.hpp).
#include "bench/suites.hpp"
#include "run/thread_limit.hpp"
#include "solver/kernels/point_simd.hpp"
#include "solver/scene/library.hpp"
#include "solver/scene/scene.hpp"
#include "solver/world/world.hpp"

#include <benchmark/benchmark.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>

#include <memory>
#include <string>
#include <vector>

namespace softlab::bench {
namespace {

void stream_triad(benchmark::State& state, std::size_t n, int threads) {
  const ThreadLimit limit(threads);
  std::vector<double> a(n), b(n, 1.0), c(n, 2.0);
  const double s = 3.0;
  const auto triad = [&] {
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, n, 1 << 14),
        [&](const tbb::blocked_range<std::size_t>& r) {
          for (std::size_t i = r.begin(); i != r.end(); ++i) a[i] = b[i] + s * c[i];
        },
        tbb::static_partitioner());
  };
  triad();  // first touch outside the timed loop
  for (auto _ : state) {
    triad();
    benchmark::DoNotOptimize(a.data());
    benchmark::ClobberMemory();
  }
  // STREAM counts 3 arrays per triad (two reads, one write), as we do.
  state.counters["GBps"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * 3.0 * 8.0 * static_cast<double>(n) / 1e9, benchmark::Counter::kIsRate);
}

// Least bytes each phase must touch for one body (see the header).
template <class Real>
double spring_bytes(const SoftBody<Real>& b) {
  const double n = static_cast<double>(b.size()), e = static_cast<double>(b.topology().edges.size());
  const double incidence =
      static_cast<double>(b.topology().point_edges.items.size() + b.topology().point_edges.offsets.size());
  return n * 4.0 * sizeof(Vec3<Real>) + e * (2.0 * sizeof(Index) + sizeof(Real)) + incidence * sizeof(Index);
}

template <class Real>
double pressure_bytes(const SoftBody<Real>& b) {
  const double n = static_cast<double>(b.size()), t = static_cast<double>(b.triangles().size());
  return n * sizeof(Vec3<Real>) + t * 3.0 * sizeof(Index);
}

template <class Real>
double integrate_bytes(const SoftBody<Real>& b) {
  const double n = static_cast<double>(b.size());
  const double incidence =
      static_cast<double>(b.topology().point_triangles.items.size() + b.topology().point_triangles.offsets.size());
  return n * 6.0 * sizeof(Vec3<Real>) + incidence * sizeof(Index);
}

// Steps a kernel run times before it starts again from the same state: 0.1 s of free fall, which
// ends above the floor.
constexpr int kWindow = 200;

void kernel_step(benchmark::State& state, const Scene& scene, int threads, bool simd = true) {
  const ThreadLimit limit(threads);
  point_simd::set_enabled(simd);
  World<double> world(scene);
  for (int k = 0; k < 20; ++k) world.step();  // past the first steps' allocations and page faults
  SoftBody<double>& moving = world.bodies().front();
  const std::vector<Vec3d> x0 = moving.x, v0 = moving.v;
  PhaseTimes sum;
  double contacts = 0;
  int steps = 0;
  for (auto _ : state) {
    if (steps++ == kWindow) {
      state.PauseTiming();
      moving.x = x0;
      moving.v = v0;
      steps = 1;
      state.ResumeTiming();
    }
    world.step();
    sum += world.step_times();
    contacts += static_cast<double>(world.contacts());
  }
  const double iters = static_cast<double>(state.iterations());
  const SoftBody<double>& body = world.bodies().front();
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(body.size()));
  state.counters["points"] = static_cast<double>(body.size());
  state.counters["contacts"] = contacts / iters;  // per step: 0, the window ends before the floor
  for (std::size_t p = 0; p < kPhaseCount; ++p)
    if (static_cast<Phase>(p) != Phase::step)
      state.counters["ms_" + std::string(kPhaseNames[p])] = 1e3 * sum.seconds[p] / iters;
  const auto rate = [&](Phase p, double bytes) { return sum[p] > 0 ? bytes * iters / sum[p] / 1e9 : 0.0; };
  // What of the step no phase timer holds (the loop over bodies, the timers themselves).
  double outside = sum[Phase::step];
  for (std::size_t p = 0; p < kPhaseCount; ++p)
    if (static_cast<Phase>(p) != Phase::step) outside -= sum.seconds[p];
  state.counters["ms_untimed"] = 1e3 * outside / iters;
  state.counters["spring_GBps"] = rate(Phase::spring, spring_bytes(body));
  state.counters["pressure_GBps"] = rate(Phase::pressure, pressure_bytes(body));
  state.counters["integrate_GBps"] = rate(Phase::integrate, integrate_bytes(body));
  point_simd::set_enabled(true);
}

// The default scene's material on an icosphere, without the fluid term: springs, gas, gravity,
// the floor (the force set the peer engines offer).
Scene no_sph_icosphere(int subdivisions) {
  Scene s = default_scene_as_icosphere(subdivisions);
  s.bodies[0].weights.beta = 0;
  return s;
}

}  // namespace

void register_kernel_benchmarks() {
  for (int threads : {1, 2}) {
    const std::size_t n = std::size_t{1} << 24;  // 3 x 128 MiB: far beyond every cache
    benchmark::RegisterBenchmark(
        ("roofline/stream_triad/doubles:" + std::to_string(n) + "/threads:" + std::to_string(threads)).c_str(),
        [n, threads](benchmark::State& s) { stream_triad(s, n, threads); })
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
  }
  for (int sub : {4, 6, 7}) {  // 2,562, 40,962 and 163,842 points
    const long n = 10L * (1L << (2 * sub)) + 2;
    auto scene = std::make_shared<const Scene>(no_sph_icosphere(sub));
    for (int threads : {1, 2})
      benchmark::RegisterBenchmark(
          ("kernels/springs_pressure_gravity_floor/points:" + std::to_string(n) + "/threads:" + std::to_string(threads))
              .c_str(),
          [scene, threads](benchmark::State& s) { kernel_step(s, *scene, threads); })
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime();
    if (SOFTLAB_POINT_AVX512 && sub >= 6)
      for (int threads : {1, 2})
        benchmark::RegisterBenchmark(("kernels_scalar/springs_pressure_gravity_floor/points:" + std::to_string(n) +
                                      "/threads:" + std::to_string(threads))
                                         .c_str(),
                                     [scene, threads](benchmark::State& s) { kernel_step(s, *scene, threads, false); })
            ->Unit(benchmark::kMillisecond)
            ->UseRealTime();
  }
}

}  // namespace softlab::bench
