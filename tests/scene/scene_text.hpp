// SPDX-License-Identifier: MIT
// What the scene tests share: a body's lines to append to a scene text, and the parse of a text
// as the file s.toml in the working folder.
#pragma once

#include "solver/scene/scene.hpp"

#include <string>

namespace softlab::test {

inline const std::string kBody = R"(
[[body]]
mesh = { generator = "icosphere", subdivisions = 1, radius = 0.1 }
)";

inline Scene parse(const std::string& text) { return parse_scene(text, "s.toml", "."); }

}  // namespace softlab::test
