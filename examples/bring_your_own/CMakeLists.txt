# A project of its own that builds on an installed softlab:
#   cmake -S examples/bring_your_own -B build/example -DCMAKE_PREFIX_PATH=PREFIX
#   cmake --build build/example && ctest --test-dir build/example
cmake_minimum_required(VERSION 3.25)
project(bring_your_own LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(softlab 0.1 REQUIRED)
enable_testing()

# The example's own backend (my_grid.hpp) and integrator (velocity_verlet.hpp), added to softlab's
# tables by registrations.cpp, in three programs:
#   my_lab        softlab's command line: my_lab list, my_lab run default --backend my_grid, ...
#   my_lab_tests  the harness: my_grid against brute force, velocity_verlet's checks (a ctest)
#   my_lab_bench  the benchmark suites: --benchmark_filter='neighbors/(grid|my_grid)/'
softlab_add_lab(my_lab SOURCES registrations.cpp)
