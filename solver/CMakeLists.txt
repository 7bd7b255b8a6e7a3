# The scenes in data/scenes/ are compiled into the binary as text.
file(GLOB SOFTLAB_SCENE_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/data/scenes/*.toml)
list(SORT SOFTLAB_SCENE_FILES)
set(scene_entries "")
foreach(scene_file IN LISTS SOFTLAB_SCENE_FILES)
  get_filename_component(scene_name ${scene_file} NAME_WE)
  file(READ ${scene_file} scene_text)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${scene_file})
  string(APPEND scene_entries "    {\"${scene_name}\", R\"softlab_scene(${scene_text})softlab_scene\"},\n")
endforeach()
configure_file(scene/builtin_scenes.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/builtin_scenes.cpp @ONLY)

# The model's rooms, lowest first (tools/check_structure.py rooms): kernels, mesh, scene, model,
# forces, collision, integrators, measures, world. Their sources are globbed: a force or an
# integrator is its file pair and one table line.
set(softlab_solver_rooms kernels mesh scene model forces collision integrators measures world)
set(softlab_solver_sources "")
foreach(room IN LISTS softlab_solver_rooms)
  file(GLOB room_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${room}/*.cpp)
  list(APPEND softlab_solver_sources ${room_sources})
endforeach()
add_library(softlab_solver ${softlab_solver_sources} ${CMAKE_CURRENT_BINARY_DIR}/builtin_scenes.cpp)
softlab_expose_headers(softlab_solver PUBLIC solver)

target_link_libraries(softlab_solver
  PUBLIC softlab_neighbors softlab_options Eigen3::Eigen TBB::tbb
  PRIVATE tomlplusplus::tomlplusplus)

