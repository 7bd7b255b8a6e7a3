// SPDX-License-Identifier: MIT
// The Google Benchmark suites as a library (softlab_bench_suites; installed, softlab::bench), so
// that a project's own NAME_bench (softlab_add_lab) runs them with its entries in the tables.
// Each suite registers when run_benchmarks starts, after every static object exists (the tables
// with the program's own entries in them, the built-in scenes). Names: docs/performance.md.
#pragma once

namespace softlab::bench {

void register_neighbor_benchmarks();   // neighbors/BACKEND/...: every backend of the table, moving points
void register_collision_benchmarks();  // collision/...
void register_solver_benchmarks();     // solver/SCENE/BACKEND/...: whole steps
void register_kernel_benchmarks();     // kernels/...: the SIMD kernels alone

// Registers the suites and what bench_registry.hpp holds (the Bullet peer series, when linked),
// records the build in the context, then runs Google Benchmark's command line: the body of a
// benchmark program's main.
int run_benchmarks(int argc, char** argv);

}  // namespace softlab::bench
