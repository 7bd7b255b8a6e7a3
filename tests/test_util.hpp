// SPDX-License-Identifier: MIT
// Helpers shared by the test binaries.
#pragma once

#include "core/types.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <string>

namespace softlab::test {

// A fresh folder under the system temp dir, removed at the end of the test.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = std::filesystem::temp_directory_path() / ("softlab_" + std::string(info ? info->name() : "test") + "_" +
                                                      std::to_string(reinterpret_cast<std::uintptr_t>(this)));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  [[nodiscard]] std::filesystem::path file(const std::string& name, const std::string& contents) const {
    const auto p = path_ / name;
    std::ofstream(p, std::ios::binary) << contents;
    return p;
  }
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

// The whole contents of a file ("" when it cannot be read).
inline std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline void write_text(const std::filesystem::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

// Runs `f`, expects an InputError whose message contains every one of `parts`.
// Runs f and expects an error of type E whose message holds every one of `parts`.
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

inline void expect_input_error(const std::function<void()>& f, std::initializer_list<std::string> parts) {
  expect_error<InputError>(f, parts, "an InputError");
}

// A usage error: an option's text, or outputs that collide (exit status 2).
inline void expect_usage_error(const std::function<void()>& f, std::initializer_list<std::string> parts) {
  expect_error<UsageError>(f, parts, "a UsageError");
}

}  // namespace softlab::test
