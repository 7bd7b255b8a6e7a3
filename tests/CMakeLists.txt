include(GoogleTest)

# One test binary per source folder it mirrors; all share the helpers in test_util.hpp.
function(softlab_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE softlab_run softlab_harness GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    SOFTLAB_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    SOFTLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

softlab_test(core_tests core/files_test.cpp)
softlab_test(mesh_tests mesh/mesh_test.cpp mesh/mesh_io_test.cpp mesh/point_order_test.cpp mesh/mesh_report_test.cpp)
softlab_test(scene_tests scene/scene_test.cpp scene/hostile_scene_test.cpp)
softlab_test(neighbors_tests neighbors/backends_test.cpp neighbors/estimate_test.cpp neighbors/kernels_test.cpp
  neighbors/registration_test.cpp)
softlab_test(solver_tests
  solver/forces_test.cpp
  solver/analytic_test.cpp
  solver/integrator_test.cpp
  solver/world_test.cpp
  solver/extremes_test.cpp
  solver/scene_physics_test.cpp
  solver/reference_test.cpp
  solver/kernels_test.cpp
  solver/force_budget_test.cpp
  solver/undulation_test.cpp
  solver/fluid_strength_test.cpp
  solver/large_step_test.cpp
  solver/body_collision_test.cpp
  solver/added_term_test.cpp)
# The harness's suites over softlab's own tables: every backend against brute force, every
# integrator's checks (harness/suites.hpp); a project's NAME_tests runs the same over its own.
add_executable(harness_tests harness_main.cpp)
target_link_libraries(harness_tests PRIVATE softlab_harness)
gtest_discover_tests(harness_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
softlab_test(poisoned_heap_tests solver/poisoned_heap_test.cpp)  # its own binary: it replaces operator new
softlab_test(run_tests run/vtk_test.cpp run/budget_table_test.cpp run/frame_table_test.cpp)
softlab_test(lab_tests lab/accuracy_test.cpp lab/sweep_test.cpp)
target_link_libraries(lab_tests PRIVATE softlab_lab)
# The seed's findings: minutes of simulation, so not under the sanitizers (label experiments),
# which do not build them either (SOFTLAB_SANITIZE: the CI time they would cost buys nothing).
if(NOT SOFTLAB_SANITIZE)
  add_executable(experiments_tests experiments/findings_test.cpp experiments/fluid_map_test.cpp)
  target_link_libraries(experiments_tests PRIVATE softlab_lab softlab_harness GTest::gtest GTest::gtest_main)
  target_include_directories(experiments_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  gtest_discover_tests(experiments_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900 LABELS experiments)
endif()

# The structure (README "Layout"): no include crosses a layer the wrong way, no file over 400
# lines or function over 80 without a reason; the checker finds planted violations of both.
find_program(SOFTLAB_PYTHON python3 REQUIRED)
set(check_structure ${SOFTLAB_PYTHON} ${PROJECT_SOURCE_DIR}/tools/check_structure.py)
add_test(NAME structure.layers COMMAND ${check_structure} layers ${PROJECT_SOURCE_DIR})
set_tests_properties(structure.layers PROPERTIES PASS_REGULAR_EXPRESSION "layers: 0 include")
add_test(NAME structure.sizes COMMAND ${check_structure} sizes ${PROJECT_SOURCE_DIR})
set_tests_properties(structure.sizes PROPERTIES PASS_REGULAR_EXPRESSION "sizes: 0 file")
add_test(NAME structure.format COMMAND ${check_structure} format ${PROJECT_SOURCE_DIR})
set_tests_properties(structure.format PROPERTIES PASS_REGULAR_EXPRESSION "format: 0 file")
add_test(NAME structure.self_test COMMAND ${check_structure} --self-test)

# The instruction-count gate's judgement: a planted 5 % regression fails and names the function
# that moved, equal and +0.5 % counts pass, a workload missing from a run fails. (Its counts are
# measured in the portable `counts` build; see bench/CMakeLists.txt.)
add_test(NAME count_gate.planted_regression COMMAND ${SOFTLAB_PYTHON} ${PROJECT_SOURCE_DIR}/tools/count_gate.py --self-test)

# The command-line tool, end to end: the README's main job in miniature.
add_test(NAME cli.list COMMAND softlab list)
set_tests_properties(cli.list PROPERTIES PASS_REGULAR_EXPRESSION "default.*symplectic_euler.*brute")
add_test(NAME cli.run_default COMMAND softlab run default --frames 20 --csv ${CMAKE_CURRENT_BINARY_DIR}/cli_default.csv)
set_tests_properties(cli.run_default PROPERTIES PASS_REGULAR_EXPRESSION "state hash: [0-9a-f]+")
add_test(NAME cli.bad_scene COMMAND softlab run ${CMAKE_CURRENT_SOURCE_DIR}/data/bad_alpha.toml)
set_tests_properties(cli.bad_scene PROPERTIES WILL_FAIL TRUE)
add_test(NAME cli.bad_scene_message COMMAND softlab run ${CMAKE_CURRENT_SOURCE_DIR}/data/bad_alpha.toml)
set_tests_properties(cli.bad_scene_message PROPERTIES PASS_REGULAR_EXPRESSION "bad_alpha.toml:[0-9]+: body\\[0\\]\\.weights\\.alpha: must be > 0")
add_test(NAME cli.neighbors_all COMMAND softlab neighbors ${CMAKE_CURRENT_SOURCE_DIR}/data/points.csv
         --radius 0.3 --backend all --pairs ${CMAKE_CURRENT_BINARY_DIR}/cli_pairs.csv)
set_tests_properties(cli.neighbors_all PROPERTIES
  PASS_REGULAR_EXPRESSION "grid +[0-9.]+ +[0-9]+ +[0-9]+ yes"
  FAIL_REGULAR_EXPRESSION " NO")
add_test(NAME cli.neighbors_pairs_file COMMAND ${CMAKE_COMMAND}
         -DPAIRS=${CMAKE_CURRENT_BINARY_DIR}/cli_pairs.csv -P ${CMAKE_CURRENT_SOURCE_DIR}/tools/check_pairs.cmake)
set_tests_properties(cli.neighbors_pairs_file PROPERTIES DEPENDS cli.neighbors_all)
add_test(NAME cli.neighbors_bad_file COMMAND softlab neighbors ${CMAKE_CURRENT_SOURCE_DIR}/data/bad_points.csv --radius 0.3)
set_tests_properties(cli.neighbors_bad_file PROPERTIES PASS_REGULAR_EXPRESSION "bad_points.csv:3: bad number")
add_test(NAME cli.neighbors_bad_radius COMMAND softlab neighbors ${CMAKE_CURRENT_SOURCE_DIR}/data/points.csv --radius -1)
set_tests_properties(cli.neighbors_bad_radius PROPERTIES PASS_REGULAR_EXPRESSION "radius must be positive")
add_test(NAME cli.list_keys COMMAND softlab list --keys)
set_tests_properties(cli.list_keys PROPERTIES
  PASS_REGULAR_EXPRESSION "body.spring.ks +ks +number +N/m +100 +stiffness per spring")
add_test(NAME cli.list_columns COMMAND softlab list --columns)
set_tests_properties(cli.list_columns PROPERTIES PASS_REGULAR_EXPRESSION "contacts.*ms_neighbors.*roughness")
# Errors by kind: a device as target and an unwritable folder are I/O failures (exit 5), not bad
# input; a full disk is tested in tests/tools/hostile_test.py (a file-size limit).
function(softlab_expect_exit name status regex)
  add_test(NAME ${name} COMMAND ${CMAKE_COMMAND} "-DCMD=${ARGN}" -DSTATUS=${status} "-DREGEX=${regex}"
           -P ${CMAKE_CURRENT_SOURCE_DIR}/tools/expect_exit.cmake)
endfunction()
softlab_expect_exit(cli.io_error_device_target 5 "I/O error: /dev/full: is a character device, not a regular file"
  $<TARGET_FILE:softlab> run default --frames 2 --csv /dev/full --summary ${CMAKE_CURRENT_BINARY_DIR}/full.summary.json)
softlab_expect_exit(cli.io_error_unwritable_folder 5 "I/O error: /proc/softlab: cannot be created"
  $<TARGET_FILE:softlab> run default --frames 2 --csv /proc/softlab/x.csv --summary ${CMAKE_CURRENT_BINARY_DIR}/x.summary.json)
softlab_expect_exit(cli.bad_input_exit 1 "bad_alpha.toml:[0-9]+: body.0..weights.alpha"
  $<TARGET_FILE:softlab> run ${CMAKE_CURRENT_SOURCE_DIR}/data/bad_alpha.toml)
softlab_expect_exit(cli.sweep_bad_shard 2 "--shard 4/4: expected I/N with 0 <= I < N"
  $<TARGET_FILE:softlab> sweep default --set alpha=1,2 --shard 4/4)
softlab_expect_exit(cli.sweep_merge_not_a_folder 1 "--merge ${CMAKE_CURRENT_BINARY_DIR}/no_such_sweep: not a folder"
  $<TARGET_FILE:softlab> sweep --merge ${CMAKE_CURRENT_BINARY_DIR}/no_such_sweep)
# A sweep killed with SIGKILL part-way, then --resume: the results of an uninterrupted sweep.
add_test(NAME cli.sweep_killed_and_resumed COMMAND ${SOFTLAB_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tools/sweep_kill_test.py
         $<TARGET_FILE:softlab> ${CMAKE_CURRENT_BINARY_DIR}/sweep_kill)
set_tests_properties(cli.sweep_killed_and_resumed PROPERTIES PASS_REGULAR_EXPRESSION "pass: the resumed sweep equals")
# MPI sweeps on 2 and 3 ranks equal one process's; one rank or the whole job killed, then
# --resume; a bad value refused once. mpirun as root needs --allow-run-as-root (the script adds
# it, and --oversubscribe for 3 ranks on 2 cores). OpenMPI's own allocations outlive MPI_Finalize,
# so LeakSanitizer is off for this test only.
find_program(SOFTLAB_MPIRUN mpirun)
if(SOFTLAB_HAVE_MPI AND SOFTLAB_MPIRUN)
  add_test(NAME cli.sweep_mpi COMMAND ${SOFTLAB_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tools/sweep_mpi_test.py
           $<TARGET_FILE:softlab> ${CMAKE_CURRENT_BINARY_DIR}/sweep_mpi)
  set_tests_properties(cli.sweep_mpi PROPERTIES PASS_REGULAR_EXPRESSION "pass: MPI sweeps" TIMEOUT 600
                       ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
endif()
# The cost map (bench/cost_map.cpp) in its quick form: its rows and what they must say. Not under
# the sanitizers: Bullet's library is not built with them, and the map times nothing there.
if(NOT SOFTLAB_SANITIZE)
  add_test(NAME cli.cost_map COMMAND ${SOFTLAB_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tools/cost_map_test.py
           $<TARGET_FILE:softlab_costmap> ${CMAKE_CURRENT_BINARY_DIR}/cost_map)
  set_tests_properties(cli.cost_map PROPERTIES PASS_REGULAR_EXPRESSION "pass: cost map" TIMEOUT 600)
endif()
# softlab installed into a prefix that is then moved, and consumed from there by its own CMake
# project (examples/bring_your_own), by pkg-config, and header by header (tests/tools/install_test.py).
# Not under the sanitizers: a consumer links the installed libraries without them.
if(NOT SOFTLAB_SANITIZE)
  add_test(NAME install.moved_prefix COMMAND ${SOFTLAB_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tools/install_test.py
           ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/install)
  set_tests_properties(install.moved_prefix PROPERTIES PASS_REGULAR_EXPRESSION "pass: installed, moved" TIMEOUT 600)
endif()
# A real single-node Slurm, started inside the test (root; Debian slurm-wlm and munge): a job
# array of 3 shards, merged, equals the one-process sweep. Skipped when not root or no Slurm.
add_test(NAME cli.sweep_slurm_array COMMAND ${SOFTLAB_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tools/slurm_array_test.py
         $<TARGET_FILE:softlab> ${CMAKE_CURRENT_BINARY_DIR}/sweep_slurm)
set_tests_properties(cli.sweep_slurm_array PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
# VTK frames and the browser viewer (tools/view). The checks need Debian's python3-vtk9 (the
# system python, not another on PATH), chromium, and tools/view's npm packages; the set-up
# (tools/install-deps.sh) installs all three.
find_program(SOFTLAB_SYSTEM_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
add_test(NAME cli.vtk_series COMMAND ${SOFTLAB_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tools/vtk_series_test.py
         $<TARGET_FILE:softlab> ${CMAKE_CURRENT_BINARY_DIR}/vtk_series)
set_tests_properties(cli.vtk_series PROPERTIES PASS_REGULAR_EXPRESSION "pass: VTK reads")
add_test(NAME cli.view_sweep_and_serve COMMAND ${SOFTLAB_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tools/view_serve_test.py
         $<TARGET_FILE:softlab> ${CMAKE_CURRENT_BINARY_DIR}/view_serve)
set_tests_properties(cli.view_sweep_and_serve PROPERTIES PASS_REGULAR_EXPRESSION "pass: softlab view wrote")
find_program(SOFTLAB_NODE node REQUIRED)
# Under a sanitizer the 6,000-frame run for the load time would take minutes and time nothing.
set(viewer_load_run "")
if(SOFTLAB_SANITIZE)
  set(viewer_load_run --skip-load-time)
endif()
add_test(NAME viewer.browser COMMAND ${SOFTLAB_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/tools/viewer_browser_test.mjs
         $<TARGET_FILE:softlab> ${PROJECT_SOURCE_DIR}/tools/view ${CMAKE_CURRENT_BINARY_DIR}/viewer_browser ${viewer_load_run})
set_tests_properties(viewer.browser PROPERTIES PASS_REGULAR_EXPRESSION "pass: the viewer draws" TIMEOUT 600)
# Every way in, tried as a hostile user would (tests/tools/hostile_test.py): one test per class of
# fault, each failing on a softlab that lets it through. The server ones run a real --serve on
# 127.0.0.1; devices and FIFOs are made inside the work folder.
foreach(case server_traversal server_robust output_targets planted_links mpi_scratch output_is_input
        names_are_not_paths two_sweeps resume_identity page_reads_its_folder inputs_devices deep_keys disk_full
        limits numbers exit_codes messages)
  add_test(NAME hostile.${case} COMMAND ${SOFTLAB_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tools/hostile_test.py
           $<TARGET_FILE:softlab> ${CMAKE_CURRENT_BINARY_DIR}/hostile/${case} ${case})
  set_tests_properties(hostile.${case} PROPERTIES PASS_REGULAR_EXPRESSION "pass: ${case}" TIMEOUT 600)
endforeach()
# OpenMPI's own allocations outlive MPI_Finalize (as in cli.sweep_mpi).
set_tests_properties(hostile.mpi_scratch PROPERTIES ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
add_test(NAME viewer.hostile_names COMMAND ${SOFTLAB_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/tools/viewer_hostile_test.mjs
         $<TARGET_FILE:softlab> ${PROJECT_SOURCE_DIR}/tools/view ${CMAKE_CURRENT_BINARY_DIR}/viewer_hostile)
set_tests_properties(viewer.hostile_names PROPERTIES PASS_REGULAR_EXPRESSION "pass: a script in an array name" TIMEOUT 300)
add_test(NAME cli.version COMMAND softlab --version)
set_tests_properties(cli.version PROPERTIES PASS_REGULAR_EXPRESSION
  "^softlab [0-9]+\\.[0-9]+\\.[0-9]+\ncommit: ([0-9a-f]+|unknown)\ncompiler: .+\ncxx_flags: .*\nkernel_isa: (avx512|scalar)")
add_test(NAME cli.help COMMAND softlab run --help)
set_tests_properties(cli.help PROPERTIES PASS_REGULAR_EXPRESSION "--frames.*--threads.*--csv")
# The docs cannot drift (tests/tools/docs_test.py): every sub-command, option, scene key, frame
# CSV column and repository path that README.md and docs/*.md name exists, asked of this softlab.
# The script first proves on a planted document that it catches a misspelling of each kind.
add_test(NAME docs.names_exist COMMAND ${SOFTLAB_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tools/docs_test.py
         $<TARGET_FILE:softlab> ${PROJECT_SOURCE_DIR})
set_tests_properties(docs.names_exist PROPERTIES
  PASS_REGULAR_EXPRESSION "self-test: the [0-9]+ planted names are caught.*docs: 0 unknown names" TIMEOUT 300)

add_test(NAME cli.accuracy_quick COMMAND softlab accuracy --quick --out ${CMAKE_CURRENT_BINARY_DIR}/accuracy_quick)
set_tests_properties(cli.accuracy_quick PROPERTIES PASS_REGULAR_EXPRESSION "accuracy: 5 studies in")
add_test(NAME cli.accuracy_bad_study COMMAND softlab accuracy stabilty)
set_tests_properties(cli.accuracy_bad_study PROPERTIES PASS_REGULAR_EXPRESSION "unknown study 'stabilty'")

# Tests that drive the softlab binary as a child process.
softlab_test(tools_tests tools/signal_test.cpp)
target_compile_definitions(tools_tests PRIVATE SOFTLAB_BINARY="$<TARGET_FILE:softlab>")
add_dependencies(tools_tests softlab)
