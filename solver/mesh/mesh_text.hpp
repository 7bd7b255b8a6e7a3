// SPDX-License-Identifier: MIT
// The text helpers the mesh readers share (OBJ in mesh_io.cpp, PLY in ply_reader.cpp): every
// failure names the file and line; internal to solver/mesh.
#pragma once

#include "solver/mesh/mesh_io.hpp"

#include <algorithm>
#include <charconv>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

namespace softlab::inline solver::mesh_text {

[[noreturn]] inline void fail(std::string_view name, std::size_t line, const std::string& what) {
  throw InputError(std::string(name) + ":" + std::to_string(line) + ": " + what);
}

[[noreturn]] inline void fail(std::string_view name, const std::string& what) {
  throw InputError(std::string(name) + ": " + what);
}

inline std::string_view trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t\r\f\v");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t\r\f\v");
  return s.substr(first, last - first + 1);
}

// Splits on blanks; returns the number of tokens written into `out` (which is reused).
inline void split(std::string_view s, std::vector<std::string_view>& out) {
  out.clear();
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t' || s[i] == '\r')) ++i;
    std::size_t j = i;
    while (j < s.size() && s[j] != ' ' && s[j] != '\t' && s[j] != '\r') ++j;
    if (j > i) out.push_back(s.substr(i, j - i));
    i = j;
  }
}

inline bool parse_double(std::string_view tok, double& out) {
  if (!tok.empty() && tok.front() == '+') tok.remove_prefix(1);
  const auto [ptr, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), out);
  return ec == std::errc() && ptr == tok.data() + tok.size();
}

inline bool parse_int(std::string_view tok, long long& out) {
  if (!tok.empty() && tok.front() == '+') tok.remove_prefix(1);
  const auto [ptr, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), out);
  return ec == std::errc() && ptr == tok.data() + tok.size();
}

inline std::string show(std::string_view tok) {
  std::string s(tok.substr(0, 40));
  for (char& c : s)
    if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7f) c = '?';
  return "'" + s + (tok.size() > 40 ? "...'" : "'");
}

// Iterates lines with their 1-based numbers.
class LineReader {
 public:
  explicit LineReader(std::string_view text) : text_(text) {}
  bool next(std::string_view& line) {
    if (pos_ >= text_.size()) return false;
    const auto end = text_.find('\n', pos_);
    const std::size_t stop = end == std::string_view::npos ? text_.size() : end;
    line = text_.substr(pos_, stop - pos_);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    pos_ = stop + 1;
    ++number_;
    return true;
  }
  [[nodiscard]] std::size_t number() const { return number_; }
  [[nodiscard]] std::size_t offset() const { return std::min(pos_, text_.size()); }

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
  std::size_t number_ = 0;
};

// Adds a face as one triangle or a fan; returns an empty string or what is wrong with it.
inline std::string add_face(Mesh& mesh, const std::vector<Index>& corners, const MeshReadOptions& options,
                            MeshReadReport* report) {
  if (corners.size() < 3) return "face has " + std::to_string(corners.size()) + " corner(s); need at least 3";
  if (corners.size() > 3 && !options.triangulate_polygons)
    return "face has " + std::to_string(corners.size()) +
           " corners; only triangles are accepted (triangulation is off)";
  for (std::size_t a = 0; a < corners.size(); ++a)
    for (std::size_t b = a + 1; b < corners.size() && b < a + 64; ++b)
      if (corners[a] == corners[b]) return "face repeats a corner (vertex " + std::to_string(corners[a] + 1) + ")";
  if (corners.size() > 3 && report) ++report->polygons_triangulated;
  for (std::size_t k = 1; k + 1 < corners.size(); ++k)
    mesh.triangles.push_back({corners[0], corners[k], corners[k + 1]});
  return {};
}

inline void check_result(const Mesh& mesh, std::string_view name, const MeshReadOptions& options) {
  if (mesh.points.empty()) fail(name, "no vertices (empty or not a mesh file)");
  if (options.require_triangles && mesh.triangles.empty()) fail(name, "no faces");
}

}  // namespace softlab::solver::mesh_text
