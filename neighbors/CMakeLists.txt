# Every .cpp here is a backend, its helpers or the table (backends.cpp): globbed, so adding a
# backend is its file pair and one table line, not an edit here as well.
file(GLOB softlab_neighbors_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(softlab_neighbors ${softlab_neighbors_sources})
softlab_expose_headers(softlab_neighbors PUBLIC neighbors)
target_include_directories(softlab_neighbors SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(softlab_neighbors
  PUBLIC softlab_core softlab_options Eigen3::Eigen TBB::tbb
  PRIVATE nanoflann::nanoflann ${OCTOMAP_LIBRARIES})
