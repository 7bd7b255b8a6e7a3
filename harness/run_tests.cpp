// SPDX-License-Identifier: MIT
#include "harness/suites.hpp"

#include <gtest/gtest.h>

namespace softlab::harness {

int run_tests(int argc, char** argv) {
  link_backend_suite();
  link_integrator_suite();
  ::testing::InitGoogleTest(&argc, argv);  // instantiates the suites over the tables as they are now
  return RUN_ALL_TESTS();
}

}  // namespace softlab::harness
