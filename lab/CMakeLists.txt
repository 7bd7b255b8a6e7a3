# The accuracy lab behind `softlab accuracy` (lab/studies.hpp).
add_library(softlab_lab
  studies.cpp
  cases.cpp
  reference.cpp
  error_study.cpp
  stability_study.cpp
  drift_study.cpp
  precision_study.cpp
  variants_study.cpp
  sweep.cpp
)
target_include_directories(softlab_lab PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(softlab_lab PUBLIC softlab_solver softlab_options)
