# libFuzzer targets for every parser that takes outside bytes (tools/fuzz.sh builds, seeds and
# runs them): meshes, points, scenes and the --set language, frames, sweep summaries, a frames
# folder's run.json, and the HTTP request path of softlab view --serve.
function(softlab_fuzz target library)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE ${library})
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endfunction()
foreach(target fuzz_obj fuzz_ply fuzz_scene fuzz_points)
  softlab_fuzz(${target} softlab_solver)
endforeach()
softlab_fuzz(fuzz_vtp softlab_run)  # a reader of the run layer (softlab view reads the frames)
softlab_fuzz(fuzz_set softlab_lab)
softlab_fuzz(fuzz_summary softlab_lab)
softlab_fuzz(fuzz_run_json softlab_cli)
softlab_fuzz(fuzz_http softlab_cli)
