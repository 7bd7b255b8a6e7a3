# The accuracy lab behind `softlab accuracy` (lab/studies.hpp) and `softlab sweep`.
file(GLOB softlab_lab_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(softlab_lab ${softlab_lab_sources})
softlab_expose_headers(softlab_lab PUBLIC lab)
target_link_libraries(softlab_lab PUBLIC softlab_run softlab_options)
