# A project of its own that builds on an installed softlab:
#   cmake -S examples/bring_your_own -B build/example -DCMAKE_PREFIX_PATH=PREFIX
cmake_minimum_required(VERSION 3.25)
project(bring_your_own LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(softlab 0.1 REQUIRED)

# The example's own backend (my_grid.hpp) and integrator (velocity_verlet.hpp), added to softlab's
# tables by registrations.cpp.
add_library(my_methods OBJECT registrations.cpp)
target_link_libraries(my_methods PUBLIC softlab::solver)

# Every backend of the table, the example's included, against brute force on random points.
add_executable(compare_backends compare_backends.cpp)
target_link_libraries(compare_backends PRIVATE my_methods softlab::neighbors)

# A built-in scene run through the solver, with KEY=VALUE settings (backend=my_grid,
# integrator=velocity_verlet): the state hash `softlab run` prints.
add_executable(run_scene run_scene.cpp)
target_link_libraries(run_scene PRIVATE my_methods softlab::solver)
