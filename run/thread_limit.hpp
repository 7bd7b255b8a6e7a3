// SPDX-License-Identifier: MIT
// The one way softlab caps its worker threads: for the lifetime of a ThreadLimit, TBB runs at
// most `threads` of them (0 leaves the default: every core).
#pragma once

#include <tbb/global_control.h>

#include <cstddef>
#include <optional>

namespace softlab::inline run {

class ThreadLimit {
 public:
  explicit ThreadLimit(int threads) {
    if (threads > 0) control_.emplace(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
  }

 private:
  std::optional<tbb::global_control> control_;
};

}  // namespace softlab::run
