# One file per sub-command (commands.hpp, the table in main.cpp).
file(GLOB softlab_cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(softlab ${softlab_cli_sources})
target_link_libraries(softlab PRIVATE softlab_lab softlab_run CLI11::CLI11)
