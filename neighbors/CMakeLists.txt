add_library(softlab_neighbors
  neighbor_search.cpp
  brute.cpp
  octree.cpp
  octomap_search.cpp
  spatial_hash.cpp
  cell_list.cpp
  compact_grid.cpp
  kdtree.cpp
  dynamic_grid.cpp
)
target_include_directories(softlab_neighbors PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(softlab_neighbors SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(softlab_neighbors
  PUBLIC softlab_options Eigen3::Eigen TBB::tbb
  PRIVATE nanoflann::nanoflann ${OCTOMAP_LIBRARIES})
