# The scenes in solver/scenes/ are compiled into the binary as text.
file(GLOB SOFTLAB_SCENE_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/scenes/*.toml)
list(SORT SOFTLAB_SCENE_FILES)
set(scene_entries "")
foreach(scene_file IN LISTS SOFTLAB_SCENE_FILES)
  get_filename_component(scene_name ${scene_file} NAME_WE)
  file(READ ${scene_file} scene_text)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${scene_file})
  string(APPEND scene_entries "    {\"${scene_name}\", R\"softlab_scene(${scene_text})softlab_scene\"},\n")
endforeach()
configure_file(scene/builtin_scenes.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/builtin_scenes.cpp @ONLY)

add_library(softlab_solver
  mesh/mesh.cpp
  mesh/mesh_io.cpp
  mesh/generators.cpp
  scene/scene.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/builtin_scenes.cpp
  soft_body.cpp
  spring_force.cpp
  sph_force.cpp
  pressure_force.cpp
  gravity_force.cpp
  integrator.cpp
  forward_euler.cpp
  symplectic_euler.cpp
  kang_desbrun.cpp
  simplified_implicit.cpp
  backward_euler.cpp
  rk4.cpp
  collision.cpp
  mesh_collider.cpp
  measures.cpp
  body_collision.cpp
  gas_control.cpp
  world.cpp
  runner.cpp
  stop_signal.cpp
)
target_include_directories(softlab_solver PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(softlab_solver PRIVATE
  SOFTLAB_MESH_DIR="${CMAKE_CURRENT_SOURCE_DIR}/meshes")
target_link_libraries(softlab_solver
  PUBLIC softlab_neighbors softlab_options Eigen3::Eigen TBB::tbb
  PRIVATE tomlplusplus::tomlplusplus)

