// SPDX-License-Identifier: MIT
// VTK XML files for ParaView and the browser viewer: PolyData (.vtp) with per-point arrays in
// raw appended binary, and a collection (.pvd) that makes the frames one time series.
//
// A .vtp says how to read its bytes in its header: byte_order="LittleEndian" and
// header_type="UInt64" (each appended block is an 8-byte byte count, then the values). softlab
// is built for little-endian machines only (a static_assert in the .cpp), so values are written
// as they are in memory: a double run's positions and velocities are the solver's bits.
//
// read_vtp reads the files write_vtp writes (raw appended data, those two header values, the
// types below) and names the file and what is wrong with anything else; it is not a reader of
// every VTK file.
#pragma once

#include "core/files.hpp"

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace softlab::inline run {

enum class VtkType { float64, float32, uint8, int64 };

[[nodiscard]] const char* vtk_type_name(VtkType t);  // "Float64", ...

// One data array: `components` values per tuple, stored as the bytes of its type.
struct VtkArray {
  std::string name;
  VtkType type = VtkType::float64;
  int components = 1;
  std::string bytes;

  template <class T>
  [[nodiscard]] static VtkArray of(std::string name, std::span<const T> values, int components = 1);
  [[nodiscard]] std::size_t tuples() const;
  // The values as doubles (every type above converts exactly).
  [[nodiscard]] std::vector<double> as_doubles() const;
};

struct VtkPolyData {
  double time = 0;                       // FieldData "TimeValue"
  VtkArray points;                       // Float64 or Float32, 3 components
  std::vector<std::uint32_t> triangles;  // 3 point indices a triangle
  std::vector<VtkArray> point_data;      // one tuple a point
  std::vector<VtkArray> cell_data;       // one tuple a triangle
  [[nodiscard]] const VtkArray* point_array(std::string_view name) const;
};

// Writes atomically (a temporary file renamed over `file`). Throws IoError.
void write_vtp(const files::Output& file, const VtkPolyData& data);
// Throws InputError naming the file and the fault.
[[nodiscard]] VtkPolyData read_vtp(const std::filesystem::path& file);
// The same from the file's bytes (`file` only names it in messages; the fuzzer's entry).
[[nodiscard]] VtkPolyData parse_vtp(std::string_view bytes, const std::filesystem::path& file);

// A .pvd collection: each data set a time step (and a part, for several bodies at one time).
struct PvdEntry {
  double time = 0;
  int part = 0;
  std::string file;  // relative to the .pvd
};
void write_pvd(const files::Output& file, std::span<const PvdEntry> entries);
[[nodiscard]] std::vector<PvdEntry> read_pvd(const std::filesystem::path& file);
[[nodiscard]] std::vector<PvdEntry> parse_pvd(std::string_view xml, const std::filesystem::path& file);

}  // namespace softlab::run
