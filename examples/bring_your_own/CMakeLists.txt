# A project of its own that builds on an installed softlab:
#   cmake -S examples/bring_your_own -B build/example -DCMAKE_PREFIX_PATH=PREFIX
cmake_minimum_required(VERSION 3.25)
project(bring_your_own LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(softlab 0.1 REQUIRED)

# Every backend of the installed table against brute force, on the consumer's own points.
add_executable(compare_backends compare_backends.cpp)
target_link_libraries(compare_backends PRIVATE softlab::neighbors)

# A built-in scene run through the solver: the state hash `softlab run` prints.
add_executable(run_scene run_scene.cpp)
target_link_libraries(run_scene PRIVATE softlab::solver)
