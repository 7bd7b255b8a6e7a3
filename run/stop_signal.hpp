// SPDX-License-Identifier: MIT
// Ctrl-C, SIGTERM, SIGHUP (the terminal closed) and SIGPIPE (a pipe's reader went away) ask a
// run to stop: the handler only sets a flag, the runner finishes its current frame, closes its
// files, marks the run as interrupted, and exits with 128 + the signal number.
#pragma once

namespace softlab::inline run {

// Installs handlers for SIGINT, SIGTERM, SIGHUP and SIGPIPE (idempotent).
void install_stop_handlers();

// The signal number received since the handlers were installed, or 0.
[[nodiscard]] int stop_requested();

// Clears the flag (tests).
void clear_stop_request();

}  // namespace softlab::run
