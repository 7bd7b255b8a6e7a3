// SPDX-License-Identifier: MIT
// Expecting an error, inside a GoogleTest test: f must throw E, and its message must hold every
// one of `parts` (a file, a line, a field, a backend's name).
#pragma once

#include "core/errors.hpp"

#include <gtest/gtest.h>

#include <functional>
#include <initializer_list>
#include <string>

namespace softlab::harness {

template <class E>
void expect_error(const std::function<void()>& f, std::initializer_list<std::string> parts, const char* kind) {
  try {
    f();
    ADD_FAILURE() << "expected " << kind << " containing '" << *parts.begin() << "'";
  } catch (const E& e) {
    const std::string msg = e.what();
    for (const std::string& p : parts)
      EXPECT_NE(msg.find(p), std::string::npos) << "message: " << msg << "\nmissing: " << p;
  }
}

// Bad input: a file, a scene field, an argument (exit status 1).
inline void expect_input_error(const std::function<void()>& f, std::initializer_list<std::string> parts) {
  expect_error<InputError>(f, parts, "an InputError");
}

// A usage error: an option's text, or outputs that collide (exit status 2).
inline void expect_usage_error(const std::function<void()>& f, std::initializer_list<std::string> parts) {
  expect_error<UsageError>(f, parts, "a UsageError");
}

}  // namespace softlab::harness
