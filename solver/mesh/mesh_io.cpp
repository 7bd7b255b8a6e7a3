#include "solver/mesh/mesh_io.hpp"

#include <algorithm>
#include <bit>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <system_error>

namespace softlab {

namespace {

[[noreturn]] void fail(std::string_view name, std::size_t line, const std::string& what) {
  throw InputError(std::string(name) + ":" + std::to_string(line) + ": " + what);
}

[[noreturn]] void fail(std::string_view name, const std::string& what) {
  throw InputError(std::string(name) + ": " + what);
}

std::string_view trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t\r\f\v");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t\r\f\v");
  return s.substr(first, last - first + 1);
}

// Splits on blanks; returns the number of tokens written into `out` (which is reused).
void split(std::string_view s, std::vector<std::string_view>& out) {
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

bool parse_double(std::string_view tok, double& out) {
  if (!tok.empty() && tok.front() == '+') tok.remove_prefix(1);
  const auto [ptr, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), out);
  return ec == std::errc() && ptr == tok.data() + tok.size();
}

bool parse_int(std::string_view tok, long long& out) {
  if (!tok.empty() && tok.front() == '+') tok.remove_prefix(1);
  const auto [ptr, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), out);
  return ec == std::errc() && ptr == tok.data() + tok.size();
}

std::string show(std::string_view tok) {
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
std::string add_face(Mesh& mesh, const std::vector<Index>& corners, const MeshReadOptions& options,
                     MeshReadReport* report) {
  if (corners.size() < 3)
    return "face has " + std::to_string(corners.size()) + " corner(s); need at least 3";
  if (corners.size() > 3 && !options.triangulate_polygons)
    return "face has " + std::to_string(corners.size()) +
           " corners; only triangles are accepted (triangulation is off)";
  for (std::size_t a = 0; a < corners.size(); ++a)
    for (std::size_t b = a + 1; b < corners.size() && b < a + 64; ++b)
      if (corners[a] == corners[b])
        return "face repeats a corner (vertex " + std::to_string(corners[a] + 1) + ")";
  if (corners.size() > 3 && report) ++report->polygons_triangulated;
  for (std::size_t k = 1; k + 1 < corners.size(); ++k)
    mesh.triangles.push_back({corners[0], corners[k], corners[k + 1]});
  return {};
}

void check_result(const Mesh& mesh, std::string_view name, const MeshReadOptions& options) {
  if (mesh.points.empty()) fail(name, "no vertices (empty or not a mesh file)");
  if (options.require_triangles && mesh.triangles.empty()) fail(name, "no faces");
}

bool iequals_ext(const std::filesystem::path& p, std::string_view ext) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return e == ext;
}

}  // namespace

std::string read_file_bytes(const std::filesystem::path& file) {
  std::error_code ec;
  const auto status = std::filesystem::status(file, ec);
  if (ec || !std::filesystem::exists(status))
    throw InputError(file.string() + ": no such file");
  if (std::filesystem::is_directory(status))
    throw InputError(file.string() + ": is a directory, not a file");
  std::FILE* f = std::fopen(file.c_str(), "rb");
  if (!f) throw InputError(file.string() + ": cannot be opened for reading (" + std::strerror(errno) + ")");
  std::string bytes;
  char buf[65536];
  std::size_t got = 0;
  while ((got = std::fread(buf, 1, sizeof buf, f)) > 0) bytes.append(buf, got);
  const bool failed = std::ferror(f) != 0;
  const int err = errno;
  std::fclose(f);
  if (failed) throw InputError(file.string() + ": read error (" + std::strerror(err) + ")");
  return bytes;
}

Mesh parse_obj(std::string_view text, std::string_view name, const MeshReadOptions& options,
               MeshReadReport* report) {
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
        fail(name, lines.number(), "vertex needs 3 coordinates, found " +
                                       std::to_string(tok.size() - 1));
      Vec3d p;
      for (int c = 0; c < 3; ++c) {
        if (!parse_double(tok[c + 1], p[c]))
          fail(name, lines.number(), "bad vertex coordinate " + show(tok[c + 1]));
        if (!std::isfinite(p[c]))
          fail(name, lines.number(), "vertex " + std::to_string(mesh.points.size() + 1) +
                                         " has a non-finite coordinate " + show(tok[c + 1]));
      }
      mesh.points.push_back(p);
    } else if (tok[0] == "f") {
      corners.clear();
      for (std::size_t k = 1; k < tok.size(); ++k) {
        const std::string_view index_tok = tok[k].substr(0, tok[k].find('/'));
        long long idx = 0;
        if (!parse_int(index_tok, idx))
          fail(name, lines.number(), "bad face index " + show(tok[k]));
        if (idx == 0) fail(name, lines.number(), "face index 0 (OBJ indices start at 1)");
        if (idx < 0) {
          idx += static_cast<long long>(mesh.points.size()) + 1;
          if (idx <= 0)
            fail(name, lines.number(), "relative face index " + show(tok[k]) +
                                           " points before the first vertex");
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
    fail(name, max_index_line, "face index " + std::to_string(max_index) +
                                   " is out of range: the file has " +
                                   std::to_string(mesh.points.size()) + " vertices");
  check_result(mesh, name, options);
  return mesh;
}

namespace {

enum class PlyType { i8, u8, i16, u16, i32, u32, f32, f64 };

bool ply_type(std::string_view s, PlyType& t) {
  if (s == "char" || s == "int8") t = PlyType::i8;
  else if (s == "uchar" || s == "uint8") t = PlyType::u8;
  else if (s == "short" || s == "int16") t = PlyType::i16;
  else if (s == "ushort" || s == "uint16") t = PlyType::u16;
  else if (s == "int" || s == "int32") t = PlyType::i32;
  else if (s == "uint" || s == "uint32") t = PlyType::u32;
  else if (s == "float" || s == "float32") t = PlyType::f32;
  else if (s == "double" || s == "float64") t = PlyType::f64;
  else return false;
  return true;
}

std::size_t ply_size(PlyType t) {
  switch (t) {
    case PlyType::i8: case PlyType::u8: return 1;
    case PlyType::i16: case PlyType::u16: return 2;
    case PlyType::i32: case PlyType::u32: case PlyType::f32: return 4;
    case PlyType::f64: return 8;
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
    case PlyType::i8: { std::int8_t v; std::memcpy(&v, p, 1); return v; }
    case PlyType::u8: { std::uint8_t v; std::memcpy(&v, p, 1); return v; }
    case PlyType::i16: { std::int16_t v; std::memcpy(&v, p, 2); return v; }
    case PlyType::u16: { std::uint16_t v; std::memcpy(&v, p, 2); return v; }
    case PlyType::i32: { std::int32_t v; std::memcpy(&v, p, 4); return v; }
    case PlyType::u32: { std::uint32_t v; std::memcpy(&v, p, 4); return v; }
    case PlyType::f32: { float v; std::memcpy(&v, p, 4); return v; }
    case PlyType::f64: { double v; std::memcpy(&v, p, 8); return v; }
  }
  return 0;
}

}  // namespace

Mesh parse_ply(std::string_view bytes, std::string_view name, const MeshReadOptions& options,
               MeshReadReport* report) {
  LineReader lines(bytes);
  std::string_view line;
  std::vector<std::string_view> tok;
  if (!lines.next(line) || trim(line) != "ply") fail(name, 1, "not a PLY file (no 'ply' magic)");
  bool binary = false, have_format = false, ended = false;
  std::vector<PlyElement> elements;
  while (lines.next(line)) {
    split(line, tok);
    if (tok.empty()) continue;
    if (tok[0] == "comment" || tok[0] == "obj_info") continue;
    if (tok[0] == "end_header") {
      ended = true;
      break;
    }
    if (tok[0] == "format") {
      if (tok.size() < 3) fail(name, lines.number(), "incomplete format line");
      if (tok[1] == "ascii") binary = false;
      else if (tok[1] == "binary_little_endian") binary = true;
      else if (tok[1] == "binary_big_endian")
        fail(name, lines.number(), "binary big-endian PLY is not supported; convert to "
                                   "binary_little_endian or ascii");
      else fail(name, lines.number(), "unknown PLY format " + show(tok[1]));
      have_format = true;
    } else if (tok[0] == "element") {
      long long count = -1;
      if (tok.size() != 3 || !parse_int(tok[2], count) || count < 0)
        fail(name, lines.number(), "element line needs a name and a non-negative count");
      elements.push_back({std::string(tok[1]), static_cast<std::size_t>(count), lines.number(), {}});
    } else if (tok[0] == "property") {
      if (elements.empty()) fail(name, lines.number(), "property before any element");
      PlyProperty prop;
      if (tok.size() == 5 && tok[1] == "list") {
        prop.is_list = true;
        if (!ply_type(tok[2], prop.count_type) || !ply_type(tok[3], prop.type))
          fail(name, lines.number(), "unknown property type in list property");
        if (prop.count_type == PlyType::f32 || prop.count_type == PlyType::f64)
          fail(name, lines.number(), "list count type must be an integer type");
        prop.name = tok[4];
      } else if (tok.size() == 3) {
        if (!ply_type(tok[1], prop.type))
          fail(name, lines.number(), "unknown property type " + show(tok[1]));
        prop.name = tok[2];
      } else {
        fail(name, lines.number(), "malformed property line");
      }
      elements.back().properties.push_back(prop);
    } else {
      fail(name, lines.number(), "unexpected header keyword " + show(tok[0]));
    }
  }
  if (!ended) fail(name, lines.number(), "truncated header (no end_header)");
  if (!have_format) fail(name, lines.number(), "header has no format line");

  // Refuse absurd counts before allocating: every element takes at least this many bytes.
  const std::size_t body_bytes = bytes.size() - lines.offset();
  {
    long double needed = 0;
    for (const PlyElement& e : elements) {
      std::size_t min_bytes = 0;
      for (const PlyProperty& p : e.properties)
        min_bytes += binary ? (p.is_list ? ply_size(p.count_type) : ply_size(p.type)) : 2;
      needed += static_cast<long double>(e.count) * static_cast<long double>(std::max<std::size_t>(min_bytes, 1));
      if (needed > static_cast<long double>(body_bytes) + 1)
        fail(name, e.header_line,
             "element '" + e.name + "' announces " + std::to_string(e.count) +
                 " entries, more than the " + std::to_string(body_bytes) +
                 " bytes after the header can hold (truncated or corrupt file)");
    }
  }

  Mesh mesh;
  std::size_t pos = lines.offset();
  std::vector<Index> corners;
  for (const PlyElement& e : elements) {
    const bool is_vertex = e.name == "vertex";
    const bool is_face = e.name == "face";
    int xyz[3] = {-1, -1, -1};
    int face_prop = -1;
    for (std::size_t k = 0; k < e.properties.size(); ++k) {
      const auto& p = e.properties[k];
      if (is_vertex && !p.is_list && (p.name == "x" || p.name == "y" || p.name == "z"))
        xyz[p.name[0] - 'x'] = static_cast<int>(k);
      if (is_face && p.is_list && (p.name == "vertex_indices" || p.name == "vertex_index"))
        face_prop = static_cast<int>(k);
    }
    if (is_vertex && (xyz[0] < 0 || xyz[1] < 0 || xyz[2] < 0))
      fail(name, e.header_line, "vertex element lacks an x, y or z property");
    if (is_face && face_prop < 0)
      fail(name, e.header_line, "face element lacks a vertex_indices list property");
    if (is_vertex) mesh.points.reserve(e.count);
    if (is_face) mesh.triangles.reserve(e.count);

    for (std::size_t i = 0; i < e.count; ++i) {
      Vec3d point = Vec3d::Zero();
      corners.clear();
      std::size_t where_line = 0;
      std::string where;
      if (!binary) {
        if (!lines.next(line))
          fail(name, lines.number(), "truncated: expected " + std::to_string(e.count) + " " +
                                         e.name + " entries, found " + std::to_string(i));
        while (trim(line).empty()) {
          if (!lines.next(line))
            fail(name, lines.number(), "truncated: expected " + std::to_string(e.count) + " " +
                                           e.name + " entries, found " + std::to_string(i));
        }
        where_line = lines.number();
        split(line, tok);
      } else {
        where = "binary " + e.name + " " + std::to_string(i) + " at byte " + std::to_string(pos);
      }
      const auto error = [&](const std::string& what) -> void {
        if (binary) fail(name, where + ": " + what);
        fail(name, where_line, what);
      };
      std::size_t t = 0;  // token cursor (ascii)
      const auto next_value = [&](PlyType type) -> double {
        if (binary) {
          const std::size_t size = ply_size(type);
          if (pos + size > bytes.size())
            error("truncated: data ends inside " + e.name + " " + std::to_string(i));
          const double v = read_binary(bytes.data() + pos, type);
          pos += size;
          return v;
        }
        if (t >= tok.size()) error("too few values for " + e.name + " " + std::to_string(i));
        double v = 0;
        if (!parse_double(tok[t], v)) error("bad number " + show(tok[t]));
        ++t;
        return v;
      };
      for (std::size_t k = 0; k < e.properties.size(); ++k) {
        const PlyProperty& p = e.properties[k];
        if (p.is_list) {
          const double count = next_value(p.count_type);
          if (count < 0 || count != std::floor(count)) error("bad list count");
          const std::size_t remaining = binary ? bytes.size() - pos : tok.size() - t;
          const std::size_t per = binary ? ply_size(p.type) : 1;
          if (static_cast<double>(remaining / per) < count)
            error("list announces " + std::to_string(static_cast<long long>(count)) +
                  " items but the data ends first (truncated)");
          for (std::size_t c = 0; c < static_cast<std::size_t>(count); ++c) {
            const double v = next_value(p.type);
            if (static_cast<int>(k) == face_prop) {
              if (v < 0 || v != std::floor(v) ||
                  v >= static_cast<double>(std::numeric_limits<Index>::max()))
                error("bad vertex index " + std::to_string(v));
              corners.push_back(static_cast<Index>(v));
            }
          }
        } else {
          const double v = next_value(p.type);
          for (int c = 0; c < 3; ++c)
            if (static_cast<int>(k) == xyz[c]) point[c] = v;
        }
      }
      if (!binary && t != tok.size())
        error("extra values after " + e.name + " " + std::to_string(i));
      if (is_vertex) {
        if (!point.allFinite())
          error("vertex " + std::to_string(i) + " has a non-finite coordinate");
        mesh.points.push_back(point);
      }
      if (is_face) {
        for (Index c : corners)
          if (c >= mesh.points.size())
            error("face " + std::to_string(i) + " uses vertex " + std::to_string(c) +
                  " but the file has " + std::to_string(mesh.points.size()) + " vertices");
        if (const std::string bad = add_face(mesh, corners, options, report); !bad.empty())
          error(bad);
      }
    }
  }
  check_result(mesh, name, options);
  return mesh;
}

Mesh read_mesh(const std::filesystem::path& file, const MeshReadOptions& options,
               MeshReadReport* report) {
  const std::string name = file.string();
  if (iequals_ext(file, ".obj")) return parse_obj(read_file_bytes(file), name, options, report);
  if (iequals_ext(file, ".ply")) return parse_ply(read_file_bytes(file), name, options, report);
  throw InputError(name + ": unknown mesh format '" + file.extension().string() +
                   "' (expected .obj or .ply)");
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
    if (tok.size() != 3)
      fail(name, lines.number(), "expected 3 values (x,y,z), found " + std::to_string(tok.size()));
    Vec3d p;
    bool numeric = true;
    for (int c = 0; c < 3; ++c) numeric = numeric && parse_double(tok[c], p[c]);
    if (!numeric) {
      if (points.empty() && lines.number() == 1) continue;  // a header line such as x,y,z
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
  return parse_point_csv(read_file_bytes(file), file.string());
}

void write_file_atomic(const std::filesystem::path& file, std::string_view contents) {
  const std::filesystem::path tmp = file.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw IoError(file.string() + ": cannot be opened for writing");
    out.write(contents.data(), static_cast<std::streamsize>(contents.size()));
    out.flush();
    if (!out) throw IoError(file.string() + ": write failed (disk full?)");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, file, ec);
  if (ec) throw IoError(file.string() + ": cannot rename temporary file: " + ec.message());
}

void write_obj(const std::filesystem::path& file, std::span<const Vec3d> points,
               std::span<const Triangle> triangles) {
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
  write_file_atomic(file, out);
}

void write_ply(const std::filesystem::path& file, std::span<const Vec3d> points,
               std::span<const Triangle> triangles, bool binary) {
  std::string out = "ply\nformat ";
  out += binary ? "binary_little_endian" : "ascii";
  out += " 1.0\ncomment written by softlab\nelement vertex " + std::to_string(points.size()) +
         "\nproperty double x\nproperty double y\nproperty double z\nelement face " +
         std::to_string(triangles.size()) + "\nproperty list uchar uint vertex_indices\nend_header\n";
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
  write_file_atomic(file, out);
}

}  // namespace softlab
