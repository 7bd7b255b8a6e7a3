// SPDX-License-Identifier: MIT
// harness_tests: the harness's suites over softlab's own tables.
#include "harness/suites.hpp"

int main(int argc, char** argv) { return softlab::harness::run_tests(argc, argv); }
