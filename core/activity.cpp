// SPDX-License-Identifier: MIT
#include "core/activity.hpp"

#include <exception>
#include <mutex>
#include <utility>

namespace softlab {

namespace {
std::mutex g_mutex;
std::string g_failed;  // set by the innermost scope an exception unwinds; the outer ones keep it
bool g_set = false;
}  // namespace

Activity::Activity(std::string what) : what_(std::move(what)), exceptions_(std::uncaught_exceptions()) {}

Activity::~Activity() {
  if (std::uncaught_exceptions() <= exceptions_) return;  // a normal end of the scope
  const std::lock_guard lock(g_mutex);
  if (!g_set) {
    g_failed = what_;
    g_set = true;
  }
}

std::string Activity::failed_during() {
  const std::lock_guard lock(g_mutex);
  g_set = false;
  return std::exchange(g_failed, {});
}

}  // namespace softlab
