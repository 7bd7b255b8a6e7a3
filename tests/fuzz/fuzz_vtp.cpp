// SPDX-License-Identifier: MIT
// Fuzz target: the .vtp and .pvd readers (softlab view reads them) must answer any bytes with a
// result or an InputError, never a crash, a hang or a sanitizer report.
#include "core/types.hpp"
#include "run/vtk_files.hpp"

#include <cstddef>
#include <cstdint>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    const softlab::VtkPolyData d = softlab::parse_vtp(bytes, "fuzz.vtp");
    for (const softlab::VtkArray& a : d.point_data) (void)a.as_doubles();
  } catch (const softlab::InputError&) {
  }
  try {
    (void)softlab::parse_pvd(bytes, "fuzz.pvd");
  } catch (const softlab::InputError&) {
  }
  return 0;
}
