// SPDX-License-Identifier: MIT
// Fuzz target: the ply reader must answer any bytes with a result or an InputError, never a
// crash, a hang or a sanitizer report.
#include "solver/mesh/mesh_io.hpp"

#include <cstddef>
#include <cstdint>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  softlab::MeshReadOptions options;
  options.require_triangles = (size % 2) == 0;  // both modes, chosen by the input
  options.triangulate_polygons = (size % 3) != 0;
  try {
    const auto result = softlab::parse_ply(text, "fuzz.ply", options);
    (void)result;
  } catch (const softlab::InputError&) {
  }
  return 0;
}
