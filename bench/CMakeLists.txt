# Google Benchmark suites. Names follow one pattern: suite/what/param:value/... (see README).
add_executable(softlab_bench solver_bench.cpp)
target_link_libraries(softlab_bench PRIVATE softlab_solver benchmark::benchmark)

# Every suite is smoke-run under ctest with a tiny minimum time (as Google Benchmark's own tests
# do), so a broken benchmark fails CI; timing itself is never asserted in tests.
if(SOFTLAB_BUILD_TESTS)
  add_test(NAME bench.smoke COMMAND softlab_bench --benchmark_min_time=0.001
                                    --benchmark_filter=solver/default/.*/threads:1)
endif()
