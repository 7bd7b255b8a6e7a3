# Google Benchmark suites, one library (softlab::bench installed: a project's NAME_bench runs
# them) and one binary. Names follow suite/what/param:value/... (see docs/performance.md "Benchmarks").
add_library(softlab_bench_suites STATIC run_benchmarks.cpp neighbors_bench.cpp collision_bench.cpp solver_bench.cpp
            kernels_bench.cpp)
softlab_expose_headers(softlab_bench_suites PUBLIC bench)
target_link_libraries(softlab_bench_suites PUBLIC softlab_run benchmark::benchmark)
add_executable(softlab_bench main.cpp)
target_link_libraries(softlab_bench PRIVATE softlab_bench_suites)

# The Bullet peer series, when Bullet 3 (Debian libbullet-dev) is installed.
find_package(Bullet CONFIG QUIET)
if(BULLET_FOUND)
  message(STATUS "Bullet ${BULLET_VERSION_STRING} found: peer benchmark series enabled")
  target_sources(softlab_bench PRIVATE bullet_peer_bench.cpp bullet_body.cpp)
  target_include_directories(softlab_bench SYSTEM PRIVATE ${BULLET_ROOT_DIR}/${BULLET_INCLUDE_DIR})
  target_link_libraries(softlab_bench PRIVATE BulletSoftBody BulletDynamics BulletCollision LinearMath)
else()
  message(STATUS "Bullet not found: no peer benchmark series (apt-get install libbullet-dev)")
endif()
# The cost map (bench/cost_map.cpp): every integrator's cost per simulated second against its
# error, and Bullet's beside it when Bullet is installed.
add_executable(softlab_costmap cost_map.cpp)
softlab_expose_headers(softlab_costmap PRIVATE bench)
target_link_libraries(softlab_costmap PRIVATE softlab_run)
if(BULLET_FOUND)
  target_sources(softlab_costmap PRIVATE bullet_body.cpp)
  target_compile_definitions(softlab_costmap PRIVATE SOFTLAB_WITH_BULLET)
  target_include_directories(softlab_costmap SYSTEM PRIVATE ${BULLET_ROOT_DIR}/${BULLET_INCLUDE_DIR})
  target_link_libraries(softlab_costmap PRIVATE BulletSoftBody BulletDynamics BulletCollision LinearMath)
endif()

# The instruction-count gate's workloads (tools/perf_gate.py --counts): one per process under
# cachegrind, built portable by the `counts` preset. No Google Benchmark in it.
add_executable(softlab_counts count_workloads.cpp)
softlab_expose_headers(softlab_counts PRIVATE bench)
target_link_libraries(softlab_counts PRIVATE softlab_run)
# In the portable build (ctest --preset counts): two workloads counted three times must repeat
# within 0.1 % (TBB's threads add a little noise), or the gate's 1 % threshold would mean nothing.
find_program(SOFTLAB_VALGRIND valgrind)
if(NOT SOFTLAB_NATIVE AND SOFTLAB_VALGRIND)
  find_program(SOFTLAB_PYTHON python3 REQUIRED)
  add_test(NAME count_gate.repeatable COMMAND ${SOFTLAB_PYTHON} ${PROJECT_SOURCE_DIR}/tools/count_gate.py
           --bin $<TARGET_FILE:softlab_counts> --repeat 3 --jobs 2 --out ${CMAKE_CURRENT_BINARY_DIR}/repeatable
           --workloads "^(default/steps:20|neighbors/grid/points:6000)$")
endif()

# Every suite is smoke-run under ctest with a tiny minimum time (as Google Benchmark's own tests
# do), so a broken benchmark fails CI; timing itself is never asserted in tests.
if(SOFTLAB_BUILD_TESTS)
  add_test(NAME bench.smoke COMMAND softlab_bench --benchmark_min_time=0.0001
           --benchmark_filter=points:500/|solver/default/brute/threads:1|leaf:10/)
endif()
