// SPDX-License-Identifier: MIT
// Reading and writing meshes and point sets: Wavefront OBJ and PLY (ASCII and binary
// little-endian).
//
// These readers are written for exact diagnostics rather than borrowed from a general loader:
// every malformed input (bad or out-of-range index, NaN/Inf coordinate, truncation, empty file,
// non-triangular face, absurd announced counts) is an InputError whose message starts with
// "FILE:LINE:" (or names the element and byte offset in binary PLY data). Announced counts are
// checked against the file size before anything is allocated.
#pragma once

#include "core/files.hpp"
#include "solver/mesh/mesh.hpp"

#include <filesystem>
#include <string_view>

namespace softlab::inline solver {

struct MeshReadOptions {
  // Faces with more than three corners are split into a fan when true, refused when false.
  bool triangulate_polygons = true;
  // A mesh for a body needs triangles; a point set (softlab neighbors) does not.
  bool require_triangles = true;
};

struct MeshReadReport {
  std::size_t polygons_triangulated = 0;
};

// Chooses the format by extension (.obj, .ply; case-insensitive).
[[nodiscard]] Mesh read_mesh(const std::filesystem::path& file, const MeshReadOptions& options = {},
                             MeshReadReport* report = nullptr);

// Parsers over bytes already in memory; `name` is used in messages. Exposed for tests and fuzzing.
[[nodiscard]] Mesh parse_obj(std::string_view text, std::string_view name, const MeshReadOptions& options = {},
                             MeshReadReport* report = nullptr);
[[nodiscard]] Mesh parse_ply(std::string_view bytes, std::string_view name, const MeshReadOptions& options = {},
                             MeshReadReport* report = nullptr);

// A point set for `softlab neighbors`: CSV (x,y,z per line; an optional header line; commas,
// semicolons or blanks between values), or the vertices of a PLY or OBJ file.
[[nodiscard]] std::vector<Vec3d> read_point_set(const std::filesystem::path& file);
[[nodiscard]] std::vector<Vec3d> parse_point_csv(std::string_view text, std::string_view name);

// Writers go through core/files.hpp: a temporary file renamed into place, so a crash never leaves
// a half-written file under the final name. Points are written with 17 significant digits.
void write_obj(const files::Output& file, std::span<const Vec3d> points, std::span<const Triangle> triangles);
void write_ply(const files::Output& file, std::span<const Vec3d> points, std::span<const Triangle> triangles,
               bool binary = true);

}  // namespace softlab::solver
