// SPDX-License-Identifier: MIT
// What the program is doing, for the one message that cannot name it at the point of failure:
// running out of memory. A scope says what it builds; when an exception unwinds through it, the
// innermost such scope is remembered, so main() can say "out of memory while building body 'b'
// (2,621,442 points)" instead of "std::bad_alloc".
#pragma once

#include <string>

namespace softlab {

class Activity {
 public:
  explicit Activity(std::string what);
  Activity(const Activity&) = delete;
  Activity& operator=(const Activity&) = delete;
  ~Activity();

  // The innermost activity an exception last unwound through (empty when none), and clears it.
  [[nodiscard]] static std::string failed_during();

 private:
  std::string what_;
  int exceptions_;
};

}  // namespace softlab
