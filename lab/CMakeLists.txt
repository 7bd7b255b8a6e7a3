# The accuracy lab behind `softlab accuracy` (lab/studies.hpp) and `softlab sweep`.
file(GLOB softlab_lab_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(softlab_lab ${softlab_lab_sources})
softlab_expose_headers(softlab_lab PUBLIC lab)
target_link_libraries(softlab_lab PUBLIC softlab_run softlab_options)

# MPI sweeps (lab/sweep_pool.hpp): with Debian's OpenMPI, `mpirun -np P softlab sweep ...`
# spreads the runs over the ranks; without it a sweep runs in one process as before.
find_package(MPI COMPONENTS CXX QUIET)
if(MPI_CXX_FOUND)
  message(STATUS "MPI ${MPI_CXX_VERSION} found: mpirun sweeps enabled")
  target_link_libraries(softlab_lab PRIVATE MPI::MPI_CXX)
  target_compile_definitions(softlab_lab PRIVATE SOFTLAB_HAVE_MPI=1)
  set(SOFTLAB_HAVE_MPI ON CACHE INTERNAL "softlab_lab is built with MPI")
else()
  set(SOFTLAB_HAVE_MPI OFF CACHE INTERNAL "softlab_lab is built with MPI")
  message(STATUS "MPI not found: sweeps run in one process (apt-get install libopenmpi-dev openmpi-bin)")
endif()
