# The harness every method meets, a library another project links too (softlab::harness):
# GoogleTest suites over softlab's tables, instantiated when the tests start, so that entries a
# program registers are tested like the built-in ones (suites.hpp). softlab's own harness_tests
# and a project's NAME_tests (softlab_add_lab, cmake/softlabLab.cmake) run them.
add_library(softlab_harness STATIC backend_suite.cpp integrator_suite.cpp run_tests.cpp)
softlab_expose_headers(softlab_harness PUBLIC harness)
target_link_libraries(softlab_harness PUBLIC softlab_run GTest::gtest)
