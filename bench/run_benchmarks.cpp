// SPDX-License-Identifier: MIT
// Every suite, and the context that records what the numbers were built for.
#include "bench/bench_registry.hpp"
#include "bench/suites.hpp"
#include "run/build_info.hpp"

#include <benchmark/benchmark.h>

#include <thread>

namespace softlab::bench {

int run_benchmarks(int argc, char** argv) {
  register_neighbor_benchmarks();
  register_collision_benchmarks();
  register_solver_benchmarks();
  register_kernel_benchmarks();
  for (const auto& r : registrations()) r();
  const BuildInfo& build = build_info();
  benchmark::AddCustomContext("softlab_version", std::string(build.version));
  benchmark::AddCustomContext("softlab_commit", std::string(build.commit));
  benchmark::AddCustomContext("compiler", std::string(build.compiler));
  benchmark::AddCustomContext("cxx_flags", std::string(build.cxx_flags));
  benchmark::AddCustomContext("kernel_isa", std::string(build.kernel_isa));
  benchmark::AddCustomContext("hardware_threads", std::to_string(std::thread::hardware_concurrency()));
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

}  // namespace softlab::bench
