// SPDX-License-Identifier: MIT
// The PLY reader (ASCII and binary little-endian): the header, a check of the announced counts
// against the bytes that follow (before anything is allocated), then each element's entries.
#include "solver/mesh/mesh_io.hpp"
#include "solver/mesh/mesh_text.hpp"

#include <bit>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>

namespace softlab::inline solver {

using namespace mesh_text;

namespace {

enum class PlyType { i8, u8, i16, u16, i32, u32, f32, f64 };

bool ply_type(std::string_view s, PlyType& t) {
  if (s == "char" || s == "int8")
    t = PlyType::i8;
  else if (s == "uchar" || s == "uint8")
    t = PlyType::u8;
  else if (s == "short" || s == "int16")
    t = PlyType::i16;
  else if (s == "ushort" || s == "uint16")
    t = PlyType::u16;
  else if (s == "int" || s == "int32")
    t = PlyType::i32;
  else if (s == "uint" || s == "uint32")
    t = PlyType::u32;
  else if (s == "float" || s == "float32")
    t = PlyType::f32;
  else if (s == "double" || s == "float64")
    t = PlyType::f64;
  else
    return false;
  return true;
}

std::size_t ply_size(PlyType t) {
  switch (t) {
    case PlyType::i8:
    case PlyType::u8:
      return 1;
    case PlyType::i16:
    case PlyType::u16:
      return 2;
    case PlyType::i32:
    case PlyType::u32:
    case PlyType::f32:
      return 4;
    case PlyType::f64:
      return 8;
  }
  return 1;
}

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::f32;
  bool is_list = false;
  PlyType count_type = PlyType::u8;
};

struct PlyElement {
  std::string name;
  std::size_t count = 0;
  std::size_t header_line = 0;
  std::vector<PlyProperty> properties;
};

double read_binary(const char* p, PlyType t) {
  static_assert(std::endian::native == std::endian::little, "binary PLY reader assumes a little-endian host");
  switch (t) {
    case PlyType::i8: {
      std::int8_t v;
      std::memcpy(&v, p, 1);
      return v;
    }
    case PlyType::u8: {
      std::uint8_t v;
      std::memcpy(&v, p, 1);
      return v;
    }
    case PlyType::i16: {
      std::int16_t v;
      std::memcpy(&v, p, 2);
      return v;
    }
    case PlyType::u16: {
      std::uint16_t v;
      std::memcpy(&v, p, 2);
      return v;
    }
    case PlyType::i32: {
      std::int32_t v;
      std::memcpy(&v, p, 4);
      return v;
    }
    case PlyType::u32: {
      std::uint32_t v;
      std::memcpy(&v, p, 4);
      return v;
    }
    case PlyType::f32: {
      float v;
      std::memcpy(&v, p, 4);
      return v;
    }
    case PlyType::f64: {
      double v;
      std::memcpy(&v, p, 8);
      return v;
    }
  }
  return 0;
}

struct PlyHeader {
  bool binary = false;
  std::vector<PlyElement> elements;
};

PlyProperty read_property(const std::vector<std::string_view>& tok, std::string_view name, std::size_t line) {
  PlyProperty prop;
  if (tok.size() == 5 && tok[1] == "list") {
    prop.is_list = true;
    if (!ply_type(tok[2], prop.count_type) || !ply_type(tok[3], prop.type))
      fail(name, line, "unknown property type in list property");
    if (prop.count_type == PlyType::f32 || prop.count_type == PlyType::f64)
      fail(name, line, "list count type must be an integer type");
    prop.name = tok[4];
  } else if (tok.size() == 3) {
    if (!ply_type(tok[1], prop.type)) fail(name, line, "unknown property type " + show(tok[1]));
    prop.name = tok[2];
  } else {
    fail(name, line, "malformed property line");
  }
  return prop;
}

PlyHeader read_header(LineReader& lines, std::string_view name) {
  std::string_view line;
  std::vector<std::string_view> tok;
  if (!lines.next(line) || trim(line) != "ply") fail(name, 1, "not a PLY file (no 'ply' magic)");
  PlyHeader h;
  bool have_format = false, ended = false;
  while (lines.next(line)) {
    split(line, tok);
    if (tok.empty() || tok[0] == "comment" || tok[0] == "obj_info") continue;
    if (tok[0] == "end_header") {
      ended = true;
      break;
    }
    if (tok[0] == "format") {
      if (tok.size() < 3) fail(name, lines.number(), "incomplete format line");
      if (tok[1] == "ascii")
        h.binary = false;
      else if (tok[1] == "binary_little_endian")
        h.binary = true;
      else if (tok[1] == "binary_big_endian")
        fail(name, lines.number(),
             "binary big-endian PLY is not supported; convert to "
             "binary_little_endian or ascii");
      else
        fail(name, lines.number(), "unknown PLY format " + show(tok[1]));
      have_format = true;
    } else if (tok[0] == "element") {
      long long count = -1;
      if (tok.size() != 3 || !parse_int(tok[2], count) || count < 0)
        fail(name, lines.number(), "element line needs a name and a non-negative count");
      h.elements.push_back({std::string(tok[1]), static_cast<std::size_t>(count), lines.number(), {}});
    } else if (tok[0] == "property") {
      if (h.elements.empty()) fail(name, lines.number(), "property before any element");
      h.elements.back().properties.push_back(read_property(tok, name, lines.number()));
    } else {
      fail(name, lines.number(), "unexpected header keyword " + show(tok[0]));
    }
  }
  if (!ended) fail(name, lines.number(), "truncated header (no end_header)");
  if (!have_format) fail(name, lines.number(), "header has no format line");
  return h;
}

// Refuses absurd counts before allocating: every element takes at least this many bytes.
void check_announced_sizes(const PlyHeader& h, std::size_t body_bytes, std::string_view name) {
  long double needed = 0;
  for (const PlyElement& e : h.elements) {
    std::size_t min_bytes = 0;
    for (const PlyProperty& p : e.properties)
      min_bytes += h.binary ? (p.is_list ? ply_size(p.count_type) : ply_size(p.type)) : 2;
    needed += static_cast<long double>(e.count) * static_cast<long double>(std::max<std::size_t>(min_bytes, 1));
    if (needed > static_cast<long double>(body_bytes) + 1)
      fail(name, e.header_line,
           "element '" + e.name + "' announces " + std::to_string(e.count) + " entries, more than the " +
               std::to_string(body_bytes) + " bytes after the header can hold (truncated or corrupt file)");
  }
}

// The values of one entry of an element: the next non-blank line's tokens (ASCII) or the next
// bytes (binary). Every error names the line, or the entry and its byte offset.
class PlyCursor {
 public:
  PlyCursor(std::string_view bytes, bool binary, LineReader& lines, std::string_view name)
      : bytes_(bytes), binary_(binary), lines_(lines), name_(name), pos_(lines.offset()) {}

  void begin_entry(const PlyElement& e, std::size_t i) {
    element_ = &e;
    index_ = i;
    t_ = 0;
    if (binary_) {
      where_ = "binary " + e.name + " " + std::to_string(i) + " at byte " + std::to_string(pos_);
      return;
    }
    std::string_view line;
    do {
      if (!lines_.next(line))
        fail(name_, lines_.number(),
             "truncated: expected " + std::to_string(e.count) + " " + e.name + " entries, found " + std::to_string(i));
    } while (trim(line).empty());
    line_ = lines_.number();
    split(line, tok_);
  }

  [[noreturn]] void error(const std::string& what) const {
    if (binary_) fail(name_, where_ + ": " + what);
    fail(name_, line_, what);
  }

  double next(PlyType type) {
    if (binary_) {
      const std::size_t size = ply_size(type);
      if (pos_ + size > bytes_.size()) error("truncated: data ends inside " + entry());
      const double v = read_binary(bytes_.data() + pos_, type);
      pos_ += size;
      return v;
    }
    if (t_ >= tok_.size()) error("too few values for " + entry());
    double v = 0;
    if (!parse_double(tok_[t_], v)) error("bad number " + show(tok_[t_]));
    ++t_;
    return v;
  }

  // How many values of `type` are left in the entry (ASCII) or the file (binary).
  [[nodiscard]] std::size_t values_left(PlyType type) const {
    return binary_ ? (bytes_.size() - pos_) / ply_size(type) : tok_.size() - t_;
  }

  void end_entry() const {
    if (!binary_ && t_ != tok_.size()) error("extra values after " + entry());
  }

 private:
  [[nodiscard]] std::string entry() const { return element_->name + " " + std::to_string(index_); }

  std::string_view bytes_;
  bool binary_;
  LineReader& lines_;
  std::string_view name_;
  std::size_t pos_;
  const PlyElement* element_ = nullptr;
  std::size_t index_ = 0, line_ = 0, t_ = 0;
  std::string where_;
  std::vector<std::string_view> tok_;
};

// Which properties hold x, y, z (vertex) and the corner list (face); -1 where absent.
struct PlyLayout {
  int xyz[3] = {-1, -1, -1};
  int face_prop = -1;
};

PlyLayout layout_of(const PlyElement& e, std::string_view name) {
  PlyLayout l;
  const bool is_vertex = e.name == "vertex", is_face = e.name == "face";
  for (std::size_t k = 0; k < e.properties.size(); ++k) {
    const auto& p = e.properties[k];
    if (is_vertex && !p.is_list && (p.name == "x" || p.name == "y" || p.name == "z"))
      l.xyz[p.name[0] - 'x'] = static_cast<int>(k);
    if (is_face && p.is_list && (p.name == "vertex_indices" || p.name == "vertex_index"))
      l.face_prop = static_cast<int>(k);
  }
  if (is_vertex && (l.xyz[0] < 0 || l.xyz[1] < 0 || l.xyz[2] < 0))
    fail(name, e.header_line, "vertex element lacks an x, y or z property");
  if (is_face && l.face_prop < 0) fail(name, e.header_line, "face element lacks a vertex_indices list property");
  return l;
}

// One entry's properties: the point's coordinates and the face's corners (others are skipped).
void read_entry(const PlyElement& e, const PlyLayout& l, PlyCursor& cur, Vec3d& point, std::vector<Index>& corners) {
  for (std::size_t k = 0; k < e.properties.size(); ++k) {
    const PlyProperty& p = e.properties[k];
    if (!p.is_list) {
      const double v = cur.next(p.type);
      for (int c = 0; c < 3; ++c)
        if (static_cast<int>(k) == l.xyz[c]) point[c] = v;
      continue;
    }
    const double count = cur.next(p.count_type);
    if (!std::isfinite(count) || count < 0 || count != std::floor(count)) cur.error("bad list count");
    if (static_cast<double>(cur.values_left(p.type)) < count) {
      char announced[32];  // a double list count can exceed every integer type
      std::snprintf(announced, sizeof announced, "%.0f", count);
      cur.error(std::string("list announces ") + announced + " items but the data ends first (truncated)");
    }
    for (std::size_t c = 0; c < static_cast<std::size_t>(count); ++c) {
      const double v = cur.next(p.type);
      if (static_cast<int>(k) != l.face_prop) continue;
      if (v < 0 || v != std::floor(v) || v >= static_cast<double>(std::numeric_limits<Index>::max()))
        cur.error("bad vertex index " + std::to_string(v));
      corners.push_back(static_cast<Index>(v));
    }
  }
  cur.end_entry();
}

void read_element(const PlyElement& e, PlyCursor& cur, Mesh& mesh, std::string_view name,
                  const MeshReadOptions& options, MeshReadReport* report) {
  const bool is_vertex = e.name == "vertex", is_face = e.name == "face";
  const PlyLayout layout = layout_of(e, name);
  if (is_vertex) mesh.points.reserve(e.count);
  if (is_face) mesh.triangles.reserve(e.count);
  std::vector<Index> corners;
  for (std::size_t i = 0; i < e.count; ++i) {
    Vec3d point = Vec3d::Zero();
    corners.clear();
    cur.begin_entry(e, i);
    read_entry(e, layout, cur, point, corners);
    if (is_vertex) {
      if (!point.allFinite()) cur.error("vertex " + std::to_string(i) + " has a non-finite coordinate");
      mesh.points.push_back(point);
    }
    if (is_face) {
      for (Index c : corners)
        if (c >= mesh.points.size())
          cur.error("face " + std::to_string(i) + " uses vertex " + std::to_string(c) + " but the file has " +
                    std::to_string(mesh.points.size()) + " vertices");
      if (const std::string bad = add_face(mesh, corners, options, report); !bad.empty()) cur.error(bad);
    }
  }
}

}  // namespace

Mesh parse_ply(std::string_view bytes, std::string_view name, const MeshReadOptions& options, MeshReadReport* report) {
  LineReader lines(bytes);
  const PlyHeader header = read_header(lines, name);
  check_announced_sizes(header, bytes.size() - lines.offset(), name);
  Mesh mesh;
  PlyCursor cursor(bytes, header.binary, lines, name);
  for (const PlyElement& e : header.elements) read_element(e, cursor, mesh, name, options, report);
  check_result(mesh, name, options);
  return mesh;
}

}  // namespace softlab::solver
