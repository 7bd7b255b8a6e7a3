cmake_minimum_required(VERSION 3.25)
project(softlab VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SOFTLAB_WERROR "Treat warnings as errors" OFF)
option(SOFTLAB_NATIVE "Build for this machine's instruction set (-march=native)" ON)
option(SOFTLAB_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SOFTLAB_BUILD_BENCH "Build the Google Benchmark suites" ON)
set(SOFTLAB_SANITIZE "" CACHE STRING "Build with these sanitizers: address,undefined | thread")
option(SOFTLAB_FUZZ "Build the libFuzzer targets (clang; implies address,undefined)" OFF)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
find_package(nanoflann REQUIRED)
find_package(octomap REQUIRED)
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)

# One place for the flags every softlab target shares. An installed softlab passes on only what
# its headers need to compile as they did here (the rounding and the instruction set); the
# warnings and the sanitizers stay in this build ($<BUILD_INTERFACE:...>).
add_library(softlab_options INTERFACE)
target_compile_options(softlab_options INTERFACE
  $<BUILD_INTERFACE:-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion>
  # Bitwise reproducibility: the same expression must round the same way in every backend and
  # at every thread count, so no fused multiply-add contraction behind our back.
  -ffp-contract=off
  # sqrt need not set errno (nothing reads it), so loops with a sqrt can vectorise; the results
  # are the same correctly rounded values.
  -fno-math-errno)
if(SOFTLAB_WERROR)
  target_compile_options(softlab_options INTERFACE $<BUILD_INTERFACE:-Werror>)
endif()
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # GCC 12 reports "maybe uninitialized" inside its own avx512fintrin.h (_mm512_undefined_*)
  # when Eigen's AVX-512 reductions are inlined; the warning is about the compiler's header.
  target_compile_options(softlab_options INTERFACE $<BUILD_INTERFACE:-Wno-maybe-uninitialized>)
endif()
if(SOFTLAB_NATIVE)
  target_compile_options(softlab_options INTERFACE -march=native)
endif()
if(SOFTLAB_FUZZ)
  set(SOFTLAB_SANITIZE "address,undefined")
  target_compile_options(softlab_options INTERFACE $<BUILD_INTERFACE:-fsanitize=fuzzer-no-link>)
endif()
if(SOFTLAB_SANITIZE)
  target_compile_options(softlab_options INTERFACE
    $<BUILD_INTERFACE:-fsanitize=${SOFTLAB_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer>)
  target_link_options(softlab_options INTERFACE $<BUILD_INTERFACE:-fsanitize=${SOFTLAB_SANITIZE}>)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # The same header, instrumented: on an AMD EPYC (Zen 5) host, -march=native with ASan makes
    # GCC 12 report _mm512_undefined_pd's deliberate self-initialisation (`__m512d __Y = __Y`,
    # inlined from Eigen's AVX-512 transposes in solver/measures.cpp) as "used uninitialized".
    # The builds without a sanitizer keep the warning.
    target_compile_options(softlab_options INTERFACE $<BUILD_INTERFACE:-Wno-uninitialized>)
  endif()
endif()

# The layers, lowest first; each includes only itself and the layers below it:
#   core/       errors, limits, reading and writing files
#   neighbors/  search backends and the basic types (points, indices, CSR)
#   solver/     the model: meshes, scenes, forces, integrators, collisions, the world
#   run/        running a scene with its outputs: the run loop, CSV, summary, progress, signals
#   lab/        the accuracy studies and sweeps;  bench/, tools/: the programs;  tests/
# A library's include directory holds a single link, to its own folder, so `#include
# "lab/..."` from solver/ does not even compile; tools/check_structure.py (a ctest) checks the
# same rule on every file's text, tests and scripts included. Installed, every layer's headers
# are real files under PREFIX/include/softlab (cmake/install.cmake).
function(softlab_expose_headers target scope folder)
  set(dir ${PROJECT_BINARY_DIR}/include/${target})
  get_filename_component(link_name ${folder} NAME)
  file(MAKE_DIRECTORY ${dir})
  file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${folder} ${dir}/${link_name} SYMBOLIC)
  target_include_directories(${target} ${scope} $<BUILD_INTERFACE:${dir}> $<INSTALL_INTERFACE:include/softlab>)
endfunction()

add_subdirectory(core)
add_subdirectory(neighbors)
add_subdirectory(solver)
add_subdirectory(run)
add_subdirectory(lab)
# The harness (harness/): the suites every method meets, built wherever GoogleTest is.
if(SOFTLAB_BUILD_TESTS)
  find_package(GTest REQUIRED)
else()
  find_package(GTest QUIET)
endif()
if(GTest_FOUND)
  add_subdirectory(harness)
endif()
add_subdirectory(tools/softlab)
add_subdirectory(tools/render)

enable_testing()  # ctest: the GoogleTest suite, or the count gate's own tests (bench/, portable builds)
if(SOFTLAB_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(SOFTLAB_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(SOFTLAB_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
include(cmake/install.cmake)  # last: it installs what the folders above made
include(cmake/softlabLab.cmake)  # softlab_add_lab, for a project that adds softlab as a subdirectory
