// One benchmark binary for every suite; context records what the numbers were built for.
#include "bench/bench_registry.hpp"
#include "neighbors/distance_kernels.hpp"

#include <benchmark/benchmark.h>

#include <thread>

#ifndef SOFTLAB_GIT_SHA
#define SOFTLAB_GIT_SHA "unknown"
#endif
#ifndef SOFTLAB_CXX_FLAGS
#define SOFTLAB_CXX_FLAGS ""
#endif

int main(int argc, char** argv) {
  for (const auto& r : softlab::bench::registrations()) r();
  benchmark::AddCustomContext("softlab_commit", SOFTLAB_GIT_SHA);
  benchmark::AddCustomContext("compiler", __VERSION__);
  benchmark::AddCustomContext("cxx_flags", SOFTLAB_CXX_FLAGS);
  benchmark::AddCustomContext("kernel_isa", softlab::neighbors::kKernelIsa);
  benchmark::AddCustomContext("hardware_threads", std::to_string(std::thread::hardware_concurrency()));
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
