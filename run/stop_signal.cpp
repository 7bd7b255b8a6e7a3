// SPDX-License-Identifier: MIT
#include "run/stop_signal.hpp"

#include <atomic>
#include <csignal>

namespace softlab::inline run {

namespace {
std::atomic<int> g_signal{0};
static_assert(std::atomic<int>::is_always_lock_free, "the signal handler needs a lock-free flag");

extern "C" void on_stop_signal(int sig) { g_signal.store(sig, std::memory_order_relaxed); }
}  // namespace

void install_stop_handlers() {
  struct sigaction action {};
  action.sa_handler = on_stop_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = 0;  // no SA_RESTART: a blocking write returns and the frame loop sees the flag
  for (int sig : {SIGINT, SIGTERM, SIGHUP, SIGPIPE}) sigaction(sig, &action, nullptr);
}

int stop_requested() { return g_signal.load(std::memory_order_relaxed); }

void clear_stop_request() { g_signal.store(0, std::memory_order_relaxed); }

}  // namespace softlab::run
