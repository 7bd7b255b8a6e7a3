# One file per sub-command (commands.hpp, the table in main.cpp).
file(GLOB softlab_cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(softlab ${softlab_cli_sources})
target_link_libraries(softlab PRIVATE softlab_lab softlab_run CLI11::CLI11)
find_package(nlohmann_json 3 REQUIRED)
target_link_libraries(softlab PRIVATE nlohmann_json::nlohmann_json)
# softlab view copies the viewer (tools/view) and its npm libraries (tools/view/node_modules).
target_compile_definitions(softlab PRIVATE SOFTLAB_VIEW_DIR="${PROJECT_SOURCE_DIR}/tools/view")
