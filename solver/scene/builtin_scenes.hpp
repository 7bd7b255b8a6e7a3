// SPDX-License-Identifier: MIT
// Scene files compiled into the binary (generated from data/scenes/*.toml at configure time),
// so `softlab run` works with no file at hand.
#pragma once

#include <span>
#include <string_view>

namespace softlab::inline solver {

struct BuiltinScene {
  std::string_view name;  // file name without .toml
  std::string_view text;
};

[[nodiscard]] std::span<const BuiltinScene> builtin_scenes();

}  // namespace softlab::solver
