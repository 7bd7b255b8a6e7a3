// SPDX-License-Identifier: MIT
// Fuzz target: the point-set reader of `softlab neighbors` must answer any bytes with points or
// an InputError, never a crash, a hang or a sanitizer report.
#include "solver/mesh/mesh_io.hpp"

#include <cstddef>
#include <cstdint>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const auto points = softlab::parse_point_csv(text, "fuzz.csv");
    (void)points;
  } catch (const softlab::InputError&) {
  }
  return 0;
}
