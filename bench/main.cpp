// SPDX-License-Identifier: MIT
// One benchmark binary for every suite; context records what the numbers were built for.
#include "bench/bench_registry.hpp"
#include "run/build_info.hpp"

#include <benchmark/benchmark.h>

#include <thread>

int main(int argc, char** argv) {
  for (const auto& r : softlab::bench::registrations()) r();
  const softlab::BuildInfo& build = softlab::build_info();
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
