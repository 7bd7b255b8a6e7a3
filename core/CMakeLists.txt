# The lowest layer: the errors every layer throws, the limits checked before allocating, and the
# one way to read and write files (core/files.hpp). It includes nothing of the layers above.
file(GLOB softlab_core_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(softlab_core ${softlab_core_sources})
softlab_expose_headers(softlab_core PUBLIC core)
# The build tree's data, for a softlab that is not installed (core/data_dir.hpp).
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/data_dir.cpp PROPERTIES COMPILE_DEFINITIONS
  "SOFTLAB_SOURCE_MESH_DIR=\"${PROJECT_SOURCE_DIR}/data/meshes\";SOFTLAB_SOURCE_VIEW_DIR=\"${PROJECT_SOURCE_DIR}/tools/view\"")
target_link_libraries(softlab_core PUBLIC softlab_options Eigen3::Eigen)
