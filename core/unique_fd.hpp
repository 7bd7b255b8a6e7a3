// SPDX-License-Identifier: MIT
// A file descriptor closed on every path out of its scope (core/files.cpp, core/locks.cpp).
#pragma once

#include <unistd.h>

#include <utility>

namespace softlab::files {

struct UniqueFd {
  int fd = -1;
  explicit UniqueFd(int f) : fd(f) {}
  UniqueFd(const UniqueFd&) = delete;
  UniqueFd& operator=(const UniqueFd&) = delete;
  ~UniqueFd() {
    if (fd >= 0) ::close(fd);
  }
  int release() { return std::exchange(fd, -1); }
};

}  // namespace softlab::files
