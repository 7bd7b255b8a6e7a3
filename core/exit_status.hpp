// SPDX-License-Identifier: MIT
// How a program of softlab ends on an error: one message on stderr, and the status docs/reliability.md
// documents for its kind (1 bad input, 2 bad usage, 3 blew up, 5 I/O, 70 a bug). Every main() uses this,
// so the statuses cannot drift apart between programs.
#pragma once

namespace softlab {

// Call inside a catch block: prints "PROGRAM: <kind>: <message>" for the exception being handled
// and returns its status. Out of memory is bad input (1), with what was being built.
[[nodiscard]] int report_current_exception(const char* program);

}  // namespace softlab
