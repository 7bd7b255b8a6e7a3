# One file per sub-command (commands.hpp, the table in cli.cpp). Everything but main() is the
# library softlab_cli (softlab::cli installed): tests and fuzzers reach the server's and the
# viewer's parsers through it, and a project's own lab (softlab_add_lab) is the same program.
file(GLOB softlab_cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM softlab_cli_sources ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
find_package(nlohmann_json 3 REQUIRED)
add_library(softlab_cli STATIC ${softlab_cli_sources})
target_include_directories(softlab_cli PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>)
target_link_libraries(softlab_cli PUBLIC softlab_lab softlab_run CLI11::CLI11 PRIVATE nlohmann_json::nlohmann_json)
# softlab view copies the viewer (tools/view) and its npm libraries (tools/view/node_modules).
add_executable(softlab main.cpp)
target_link_libraries(softlab PRIVATE softlab_cli)
