add_executable(softlab main.cpp)
target_link_libraries(softlab PRIVATE softlab_solver softlab_lab CLI11::CLI11)
