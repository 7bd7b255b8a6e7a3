add_executable(softlab main.cpp)
target_link_libraries(softlab PRIVATE softlab_solver CLI11::CLI11)
