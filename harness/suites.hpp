// SPDX-License-Identifier: MIT
// The harness's suites, GoogleTest tests over softlab's tables, for any program that links
// softlab::harness: softlab's own harness_tests, and a project's NAME_tests (softlab_add_lab).
//   All/Backend.*/NAME      every backend against brute force (backend_suite.cpp)
//   All/Integrator.*/NAME   every integrator: free fall, a spring's period, momentum, 1 and 2
//                           threads (integrator_suite.cpp)
// Each is instantiated over its table when the tests start, so the entries a program registers
// (RegisterBackend, RegisterIntegrator) are tested like the built-in ones.
#pragma once

namespace softlab::harness {

// Runs the suites (and any other test linked in) with GoogleTest's command line: the body of a
// test program's main.
int run_tests(int argc, char** argv);

// Each suite's file defines its function, so that a program that calls run_tests links it.
void link_backend_suite();
void link_integrator_suite();

}  // namespace softlab::harness
