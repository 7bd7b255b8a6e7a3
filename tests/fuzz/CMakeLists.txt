# libFuzzer targets for every reader of user files (tools/fuzz.sh builds, seeds and runs them).
foreach(target fuzz_obj fuzz_ply fuzz_scene fuzz_points)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE softlab_solver)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
add_executable(fuzz_vtp fuzz_vtp.cpp)  # a reader of the run layer (softlab view reads the frames)
target_link_libraries(fuzz_vtp PRIVATE softlab_run)
target_link_options(fuzz_vtp PRIVATE -fsanitize=fuzzer)
