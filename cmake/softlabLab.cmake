# softlab_add_lab(NAME SOURCES file...): a project's own lab. The SOURCES hold its methods and
# their registrations (RegisterBackend, RegisterIntegrator); they are compiled once and linked
# into three programs, each with the project's entries in softlab's tables:
#   NAME        softlab's whole command line: run, sweep, neighbors, accuracy, view, list
#   NAME_tests  the harness (softlab::harness): every backend against brute force, every
#               integrator's checks; GoogleTest's options; a ctest when testing is enabled
#   NAME_bench  the Google Benchmark suites (softlab::bench); Google Benchmark's options
# The programs find the scenes and meshes of the softlab they were built against
# (softlab_DATA_DIR), or those SOFTLAB_DATA_DIR names.
set(_softlab_lab_main ${CMAKE_CURRENT_LIST_DIR}/softlab_lab_main.cpp.in)

function(softlab_add_lab name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "" "SOURCES")
  if(NOT arg_SOURCES OR arg_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "softlab_add_lab(${name} SOURCES file...): the sources of the project's methods are missing "
                        "or mixed with '${arg_UNPARSED_ARGUMENTS}'")
  endif()
  add_library(${name}_methods OBJECT ${arg_SOURCES})
  target_link_libraries(${name}_methods PUBLIC softlab::lab)
  set(SOFTLAB_LAB_NAME ${name})
  set(SOFTLAB_LAB_DATA_DIR "${softlab_DATA_DIR}")
  # program, the library it runs, and that library's entry point
  set(programs "${name}|cli|softlab::cli|run_cli" "${name}_tests|harness|softlab::harness|run_tests"
               "${name}_bench|bench|softlab::bench|run_benchmarks")
  foreach(program IN LISTS programs)
    string(REPLACE "|" ";" fields "${program}")
    list(GET fields 0 SOFTLAB_LAB_PROGRAM)
    list(GET fields 1 part)
    list(GET fields 2 library)
    list(GET fields 3 SOFTLAB_LAB_ENTRY)
    if(NOT TARGET ${library})
      message(STATUS "softlab_add_lab(${name}): no ${SOFTLAB_LAB_PROGRAM}, this softlab was built without ${library}")
      continue()
    endif()
    set(SOFTLAB_LAB_NAMESPACE softlab::${part})
    set(main ${CMAKE_CURRENT_BINARY_DIR}/${name}_lab/${SOFTLAB_LAB_PROGRAM}_main.cpp)
    configure_file(${_softlab_lab_main} ${main} @ONLY)
    add_executable(${SOFTLAB_LAB_PROGRAM} ${main})
    target_link_libraries(${SOFTLAB_LAB_PROGRAM} PRIVATE ${name}_methods ${library})
  endforeach()
  if(TARGET ${name}_tests)
    add_test(NAME ${name}_tests COMMAND ${name}_tests)
  endif()
endfunction()
