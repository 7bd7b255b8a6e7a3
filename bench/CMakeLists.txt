# Google Benchmark suites, one binary. Names follow suite/what/param:value/... (see README).
add_executable(softlab_bench main.cpp neighbors_bench.cpp collision_bench.cpp solver_bench.cpp kernels_bench.cpp)
softlab_expose_headers(softlab_bench PRIVATE bench)
target_link_libraries(softlab_bench PRIVATE softlab_run benchmark::benchmark)

# The Bullet peer series, when Bullet 3 (Debian libbullet-dev) is installed.
find_package(Bullet CONFIG QUIET)
if(BULLET_FOUND)
  message(STATUS "Bullet ${BULLET_VERSION_STRING} found: peer benchmark series enabled")
  target_sources(softlab_bench PRIVATE bullet_peer_bench.cpp)
  target_include_directories(softlab_bench SYSTEM PRIVATE ${BULLET_ROOT_DIR}/${BULLET_INCLUDE_DIR})
  target_link_libraries(softlab_bench PRIVATE BulletSoftBody BulletDynamics BulletCollision LinearMath)
else()
  message(STATUS "Bullet not found: no peer benchmark series (apt-get install libbullet-dev)")
endif()
execute_process(COMMAND git rev-parse --short HEAD WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                OUTPUT_VARIABLE softlab_sha OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
string(TOUPPER "${CMAKE_BUILD_TYPE}" softlab_build_type)
target_compile_definitions(softlab_bench PRIVATE
  SOFTLAB_GIT_SHA="${softlab_sha}"
  SOFTLAB_CXX_FLAGS="${CMAKE_CXX_FLAGS_${softlab_build_type}} $<IF:$<BOOL:${SOFTLAB_NATIVE}>,-march=native,>")

# Every suite is smoke-run under ctest with a tiny minimum time (as Google Benchmark's own tests
# do), so a broken benchmark fails CI; timing itself is never asserted in tests.
if(SOFTLAB_BUILD_TESTS)
  add_test(NAME bench.smoke COMMAND softlab_bench --benchmark_min_time=0.0001
           --benchmark_filter=points:500/|solver/default/brute/threads:1|leaf:10/)
endif()
