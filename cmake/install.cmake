# Installing softlab: `cmake --install BUILD --prefix P` gives
#   P/bin/softlab, P/bin/softlab-render  the programs
#   P/lib/libsoftlab_*.a                 the layers: softlab::core, ::neighbors, ::solver, ::run, ::lab;
#                                        the command line softlab::cli; the harness's suites
#                                        softlab::harness and the benchmarks softlab::bench (when
#                                        GoogleTest and Google Benchmark are there)
#   P/include/softlab/LAYER/...          their headers, real files (-I P/include/softlab)
#   P/lib/cmake/softlab/                 softlabConfig.cmake and its version: find_package(softlab),
#                                        and softlab_add_lab (softlabLab.cmake)
#   P/lib/pkgconfig/softlab.pc           pkg-config --cflags --libs softlab
#   P/share/softlab/                     meshes, scenes and the viewer's files, which the programs
#                                        find from their own path (core/data_dir.hpp): P may move
#   P/share/doc/softlab/                 LICENSE and THIRD_PARTY_NOTICES.md
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(softlab_layers core neighbors solver run lab)
set(softlab_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/softlab)
set_target_properties(softlab_options PROPERTIES EXPORT_NAME options)
foreach(layer IN LISTS softlab_layers)
  set_target_properties(softlab_${layer} PROPERTIES EXPORT_NAME ${layer})
  add_library(softlab::${layer} ALIAS softlab_${layer})  # the same names in a build tree (add_subdirectory)
  # The scene reader's own TOML helpers stay inside: no installed header includes toml++.
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${layer}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/softlab/${layer}
          FILES_MATCHING PATTERN "*.hpp" PATTERN "toml_fields.hpp" EXCLUDE PATTERN "schema_keys.hpp" EXCLUDE
          PATTERN "scene_reader.hpp" EXCLUDE)
endforeach()

# The programs' parts a project's own lab links (softlab_add_lab): the command line, and the
# harness and the benchmark suites where this build has them. Their headers: the entry points.
set(softlab_parts softlab_cli:cli softlab_harness:harness softlab_bench_suites:bench)
set(softlab_installed softlab_options softlab_core softlab_neighbors softlab_solver softlab_run softlab_lab)
set(SOFTLAB_HAVE_HARNESS 0)
set(SOFTLAB_HAVE_BENCH 0)
foreach(part IN LISTS softlab_parts)
  string(REPLACE ":" ";" part ${part})
  list(GET part 0 target)
  list(GET part 1 export_name)
  if(TARGET ${target})
    set_target_properties(${target} PROPERTIES EXPORT_NAME ${export_name})
    add_library(softlab::${export_name} ALIAS ${target})
    list(APPEND softlab_installed ${target})
  endif()
endforeach()
if(TARGET softlab_harness)
  set(SOFTLAB_HAVE_HARNESS 1)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/harness/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/softlab/harness
          FILES_MATCHING PATTERN "*.hpp")
endif()
if(TARGET softlab_bench_suites)
  set(SOFTLAB_HAVE_BENCH 1)
  install(FILES ${PROJECT_SOURCE_DIR}/bench/suites.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/softlab/bench)
endif()
install(TARGETS ${softlab_installed}
        EXPORT softlabTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS softlab RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
if(TARGET softlab-render)
  install(TARGETS softlab-render RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
install(EXPORT softlabTargets NAMESPACE softlab:: DESTINATION ${softlab_cmake_dir})
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/softlabConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/softlabConfig.cmake INSTALL_DESTINATION ${softlab_cmake_dir})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/softlabConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)  # 0.x: a minor version may break
install(FILES ${PROJECT_BINARY_DIR}/softlabConfig.cmake ${PROJECT_BINARY_DIR}/softlabConfigVersion.cmake
              ${CMAKE_CURRENT_LIST_DIR}/softlabLab.cmake ${CMAKE_CURRENT_LIST_DIR}/softlab_lab_main.cpp.in
        DESTINATION ${softlab_cmake_dir})

# pkg-config: the layers are static archives, so Libs names what they link, lowest last.
set(softlab_pc_cflags "-ffp-contract=off -fno-math-errno")
if(SOFTLAB_NATIVE)
  string(APPEND softlab_pc_cflags " -march=native")
endif()
set(softlab_pc_requires "eigen3 tbb octomap tomlplusplus")
configure_file(${CMAKE_CURRENT_LIST_DIR}/softlab.pc.in ${PROJECT_BINARY_DIR}/softlab.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/softlab.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

install(DIRECTORY ${PROJECT_SOURCE_DIR}/data/meshes ${PROJECT_SOURCE_DIR}/data/scenes
        DESTINATION ${CMAKE_INSTALL_DATADIR}/softlab)
set(view ${PROJECT_SOURCE_DIR}/tools/view)
install(FILES ${view}/index.html ${view}/viewer.js ${view}/viewer.css DESTINATION ${CMAKE_INSTALL_DATADIR}/softlab/view)
foreach(file three/build/three.min.js three/LICENSE uplot/dist/uPlot.iife.min.js uplot/dist/uPlot.min.css uplot/LICENSE)
  get_filename_component(dir ${file} DIRECTORY)
  # npm ci (tools/install-deps.sh) puts them there; without them `softlab view` says so.
  install(FILES ${view}/node_modules/${file} DESTINATION ${CMAKE_INSTALL_DATADIR}/softlab/view/node_modules/${dir}
          OPTIONAL)
endforeach()
install(FILES ${PROJECT_SOURCE_DIR}/LICENSE ${PROJECT_SOURCE_DIR}/THIRD_PARTY_NOTICES.md
        DESTINATION ${CMAKE_INSTALL_DOCDIR})
