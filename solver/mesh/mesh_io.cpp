// SPDX-License-Identifier: MIT
#include "solver/mesh/mesh_io.hpp"

#include "solver/mesh/mesh_text.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <system_error>

namespace softlab::inline solver {

using namespace mesh_text;

namespace {

bool iequals_ext(const std::filesystem::path& p, std::string_view ext) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return e == ext;
}

}  // namespace

Mesh parse_obj(std::string_view text, std::string_view name, const MeshReadOptions& options, MeshReadReport* report) {
  Mesh mesh;
  LineReader lines(text);
  std::string_view line;
  std::vector<std::string_view> tok;
  std::vector<Index> corners;
  // Faces may name vertices that appear later in the file; the range is checked at the end and
  // reported with the line that used the largest index.
  std::size_t max_index_line = 0;
  long long max_index = 0;
  while (lines.next(line)) {
    line = trim(line);
    if (line.empty() || line.front() == '#') continue;
    if (line.find('\0') != std::string_view::npos)
      fail(name, lines.number(), "binary data (NUL byte) in a text OBJ file");
    split(line, tok);
    if (tok[0] == "v") {
      if (tok.size() < 4)
        fail(name, lines.number(), "vertex needs 3 coordinates, found " + std::to_string(tok.size() - 1));
      Vec3d p;
      for (int c = 0; c < 3; ++c) {
        if (!parse_double(tok[c + 1], p[c])) fail(name, lines.number(), "bad vertex coordinate " + show(tok[c + 1]));
        if (!std::isfinite(p[c]))
          fail(name, lines.number(),
               "vertex " + std::to_string(mesh.points.size() + 1) + " has a non-finite coordinate " + show(tok[c + 1]));
      }
      mesh.points.push_back(p);
    } else if (tok[0] == "f") {
      corners.clear();
      for (std::size_t k = 1; k < tok.size(); ++k) {
        const std::string_view index_tok = tok[k].substr(0, tok[k].find('/'));
        long long idx = 0;
        if (!parse_int(index_tok, idx)) fail(name, lines.number(), "bad face index " + show(tok[k]));
        if (idx == 0) fail(name, lines.number(), "face index 0 (OBJ indices start at 1)");
        if (idx < 0) {
          idx += static_cast<long long>(mesh.points.size()) + 1;
          if (idx <= 0)
            fail(name, lines.number(), "relative face index " + show(tok[k]) + " points before the first vertex");
        }
        if (idx > static_cast<long long>(std::numeric_limits<Index>::max()))
          fail(name, lines.number(), "face index " + show(tok[k]) + " is out of range");
        if (idx > max_index) {
          max_index = idx;
          max_index_line = lines.number();
        }
        corners.push_back(static_cast<Index>(idx - 1));
      }
      if (const std::string bad = add_face(mesh, corners, options, report); !bad.empty())
        fail(name, lines.number(), bad);
    }
    // vt, vn, o, g, s, usemtl, mtllib, l, p: not needed for a soft body's surface.
  }
  if (max_index > static_cast<long long>(mesh.points.size()))
    fail(name, max_index_line,
         "face index " + std::to_string(max_index) + " is out of range: the file has " +
             std::to_string(mesh.points.size()) + " vertices");
  check_result(mesh, name, options);
  return mesh;
}

Mesh read_mesh(const std::filesystem::path& file, const MeshReadOptions& options, MeshReadReport* report) {
  const std::string name = file.string();
  if (iequals_ext(file, ".obj")) return parse_obj(files::read_file(file), name, options, report);
  if (iequals_ext(file, ".ply")) return parse_ply(files::read_file(file), name, options, report);
  throw InputError(name + ": unknown mesh format '" + file.extension().string() + "' (expected .obj or .ply)");
}

std::vector<Vec3d> parse_point_csv(std::string_view text, std::string_view name) {
  std::vector<Vec3d> points;
  LineReader lines(text);
  std::string_view line;
  std::vector<std::string_view> tok;
  std::string buffer;
  while (lines.next(line)) {
    line = trim(line);
    if (line.empty() || line.front() == '#') continue;
    if (line.find('\0') != std::string_view::npos)
      fail(name, lines.number(), "binary data (NUL byte) in a text point file");
    buffer.assign(line);
    for (char& c : buffer)
      if (c == ',' || c == ';') c = ' ';
    split(buffer, tok);
    if (tok.size() != 3) fail(name, lines.number(), "expected 3 values (x,y,z), found " + std::to_string(tok.size()));
    Vec3d p;
    int numbers = 0;
    for (int c = 0; c < 3; ++c) numbers += parse_double(tok[c], p[c]) ? 1 : 0;
    if (numbers < 3) {
      // A header names its columns (x,y,z): no field of it is a number. A first line with some
      // numbers is a data row with a typo, and is refused as one.
      if (numbers == 0 && points.empty() && lines.number() == 1) continue;
      fail(name, lines.number(), "bad number in " + show(line));
    }
    if (!p.allFinite()) fail(name, lines.number(), "non-finite coordinate in " + show(line));
    points.push_back(p);
  }
  if (points.empty()) fail(name, "no points");
  return points;
}

std::vector<Vec3d> read_point_set(const std::filesystem::path& file) {
  MeshReadOptions o;
  o.require_triangles = false;
  if (iequals_ext(file, ".obj") || iequals_ext(file, ".ply")) return read_mesh(file, o).points;
  return parse_point_csv(files::read_file(file), file.string());
}

void write_obj(const files::Output& file, std::span<const Vec3d> points, std::span<const Triangle> triangles) {
  std::string out;
  out.reserve(points.size() * 60 + triangles.size() * 24);
  char buf[128];
  for (const Vec3d& p : points) {
    const int len = std::snprintf(buf, sizeof buf, "v %.17g %.17g %.17g\n", p.x(), p.y(), p.z());
    out.append(buf, static_cast<std::size_t>(len));
  }
  for (const Triangle& t : triangles) {
    const int len = std::snprintf(buf, sizeof buf, "f %u %u %u\n", t[0] + 1, t[1] + 1, t[2] + 1);
    out.append(buf, static_cast<std::size_t>(len));
  }
  file.write_atomic(out);
}

void write_ply(const files::Output& file, std::span<const Vec3d> points, std::span<const Triangle> triangles,
               bool binary) {
  std::string out = "ply\nformat ";
  out += binary ? "binary_little_endian" : "ascii";
  out += " 1.0\ncomment written by softlab\nelement vertex " + std::to_string(points.size()) +
         "\nproperty double x\nproperty double y\nproperty double z\nelement face " + std::to_string(triangles.size()) +
         "\nproperty list uchar uint vertex_indices\nend_header\n";
  char buf[128];
  for (const Vec3d& p : points) {
    if (binary) {
      out.append(reinterpret_cast<const char*>(p.data()), 3 * sizeof(double));
    } else {
      const int len = std::snprintf(buf, sizeof buf, "%.17g %.17g %.17g\n", p.x(), p.y(), p.z());
      out.append(buf, static_cast<std::size_t>(len));
    }
  }
  for (const Triangle& t : triangles) {
    if (binary) {
      out.push_back(3);
      out.append(reinterpret_cast<const char*>(t.data()), 3 * sizeof(Index));
    } else {
      const int len = std::snprintf(buf, sizeof buf, "3 %u %u %u\n", t[0], t[1], t[2]);
      out.append(buf, static_cast<std::size_t>(len));
    }
  }
  file.write_atomic(out);
}

}  // namespace softlab::solver
