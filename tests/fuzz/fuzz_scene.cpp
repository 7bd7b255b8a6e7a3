// SPDX-License-Identifier: MIT
// Fuzz target: the scene parser and validator must answer any bytes with a scene or an
// InputError, never a crash, a hang or a sanitizer report.
#include "solver/scene/scene.hpp"

#include <cstddef>
#include <cstdint>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const softlab::Scene scene = softlab::parse_scene(text, "fuzz.toml", softlab::mesh_dir());
    (void)scene;
  } catch (const softlab::InputError&) {
  }
  return 0;
}
