# One file per sub-command (commands.hpp, the table in main.cpp). Everything but main() is the
# library softlab_cli, so that tests and fuzzers reach the server's and the viewer's parsers.
file(GLOB softlab_cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM softlab_cli_sources ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
find_package(nlohmann_json 3 REQUIRED)
add_library(softlab_cli STATIC ${softlab_cli_sources})
target_include_directories(softlab_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(softlab_cli PUBLIC softlab_lab softlab_run CLI11::CLI11 PRIVATE nlohmann_json::nlohmann_json)
# softlab view copies the viewer (tools/view) and its npm libraries (tools/view/node_modules).
add_executable(softlab main.cpp)
target_link_libraries(softlab PRIVATE softlab_cli)
