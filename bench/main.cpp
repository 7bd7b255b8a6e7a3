// SPDX-License-Identifier: MIT
// softlab_bench: every suite over softlab's own tables, with the Bullet peer series when linked.
#include "bench/suites.hpp"

int main(int argc, char** argv) { return softlab::bench::run_benchmarks(argc, argv); }
