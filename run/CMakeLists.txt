# Running a scene with its outputs; used by tools/, lab/ and bench/.
find_package(nlohmann_json 3 REQUIRED)
file(GLOB softlab_run_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(softlab_run ${softlab_run_sources})
softlab_expose_headers(softlab_run PUBLIC run)
target_link_libraries(softlab_run PUBLIC softlab_solver softlab_options PRIVATE nlohmann_json::nlohmann_json)
