add_library(softlab_neighbors
  neighbor_search.cpp
  brute.cpp
)
target_include_directories(softlab_neighbors PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(softlab_neighbors PUBLIC softlab_options Eigen3::Eigen TBB::tbb)
