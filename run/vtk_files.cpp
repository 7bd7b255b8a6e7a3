// SPDX-License-Identifier: MIT
#include "run/vtk_files.hpp"

#include "core/types.hpp"
#include "solver/mesh/mesh_io.hpp"

#include <bit>
#include <charconv>
#include <cstdio>
#include <cstring>

namespace softlab::inline run {

static_assert(std::endian::native == std::endian::little,
              "the .vtp writer stores values as they are in memory and says LittleEndian");

namespace {

std::size_t type_size(VtkType t) {
  switch (t) {
    case VtkType::float64:
      return 8;
    case VtkType::float32:
      return 4;
    case VtkType::uint8:
      return 1;
    case VtkType::int64:
      return 8;
  }
  return 1;
}

template <class T>
constexpr VtkType type_of() {
  if constexpr (std::is_same_v<T, double>)
    return VtkType::float64;
  else if constexpr (std::is_same_v<T, float>)
    return VtkType::float32;
  else if constexpr (std::is_same_v<T, std::uint8_t>)
    return VtkType::uint8;
  else
    return VtkType::int64;
}

// Appends an array's DataArray element and its block (an 8-byte size, then the bytes).
void add_array(std::string& xml, std::string& blocks, const VtkArray& a, const char* indent) {
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "%s<DataArray type=\"%s\" Name=\"%s\" NumberOfComponents=\"%d\" NumberOfTuples=\"%zu\" "
                "format=\"appended\" offset=\"%zu\"/>\n",
                indent, vtk_type_name(a.type), a.name.c_str(), a.components, a.tuples(), blocks.size());
  xml += buf;
  const std::uint64_t n = a.bytes.size();
  blocks.append(reinterpret_cast<const char*>(&n), sizeof n);
  blocks += a.bytes;
}

// The value of attribute `name` in the element that starts at `from` (empty when absent).
std::string attribute(std::string_view xml, std::size_t from, std::string_view name) {
  const std::size_t end = xml.find('>', from);
  std::string key = " ";
  key.append(name).append("=\"");
  const std::size_t at = xml.find(key, from);
  if (at == std::string_view::npos || at > end) return {};
  const std::size_t start = at + key.size();
  return std::string(xml.substr(start, xml.find('"', start) - start));
}

long long number(const std::string& text, const std::filesystem::path& file, std::string_view what) {
  long long v = 0;
  const auto r = std::from_chars(text.data(), text.data() + text.size(), v);
  if (text.empty() || r.ec != std::errc() || r.ptr != text.data() + text.size() || v < 0)
    throw InputError(file.string() + ": " + std::string(what) + " is '" + text + "', not a count");
  return v;
}

VtkType type_named(const std::string& name, const std::filesystem::path& file) {
  for (VtkType t : {VtkType::float64, VtkType::float32, VtkType::uint8, VtkType::int64})
    if (name == vtk_type_name(t)) return t;
  throw InputError(file.string() + ": DataArray type '" + name + "' is not one softlab writes");
}

struct Reader {
  std::string_view text;
  std::filesystem::path file;
  std::size_t data_start = 0;  // the byte after AppendedData's '_'

  [[noreturn]] void fail(const std::string& what) const { throw InputError(file.string() + ": " + what); }

  // The DataArray that starts at `at`, its bytes taken from the appended block.
  VtkArray array_at(std::size_t at) const {
    VtkArray a;
    a.name = attribute(text, at, "Name");
    a.type = type_named(attribute(text, at, "type"), file);
    const std::string comps = attribute(text, at, "NumberOfComponents");
    a.components = comps.empty() ? 1 : static_cast<int>(number(comps, file, "NumberOfComponents"));
    if (attribute(text, at, "format") != "appended") fail("DataArray '" + a.name + "' is not in appended format");
    const auto offset = static_cast<std::size_t>(number(attribute(text, at, "offset"), file, "offset"));
    const std::size_t head = data_start + offset;
    std::uint64_t n = 0;
    if (a.components < 1 || head + sizeof n > text.size())
      fail("DataArray '" + a.name + "' lies past the end of the file");
    std::memcpy(&n, text.data() + head, sizeof n);
    if (n > text.size() - head - sizeof n || n % type_size(a.type) != 0)
      fail("DataArray '" + a.name + "' is cut short or has a size that is not whole values");
    a.bytes.assign(text.data() + head + sizeof n, n);
    return a;
  }

  // Every DataArray between `from` and the closing tag `close`.
  std::vector<VtkArray> arrays_in(std::size_t from, std::string_view close) const {
    std::vector<VtkArray> out;
    const std::size_t end = text.find(close, from);
    for (std::size_t at = text.find("<DataArray", from); at < end; at = text.find("<DataArray", at + 1))
      out.push_back(array_at(at));
    return out;
  }
};

}  // namespace

const char* vtk_type_name(VtkType t) {
  switch (t) {
    case VtkType::float64:
      return "Float64";
    case VtkType::float32:
      return "Float32";
    case VtkType::uint8:
      return "UInt8";
    case VtkType::int64:
      return "Int64";
  }
  return "?";
}

template <class T>
VtkArray VtkArray::of(std::string name, std::span<const T> values, int components) {
  VtkArray a{std::move(name), type_of<T>(), components, {}};
  a.bytes.assign(reinterpret_cast<const char*>(values.data()), values.size_bytes());
  return a;
}
template VtkArray VtkArray::of<double>(std::string, std::span<const double>, int);
template VtkArray VtkArray::of<float>(std::string, std::span<const float>, int);
template VtkArray VtkArray::of<std::uint8_t>(std::string, std::span<const std::uint8_t>, int);
template VtkArray VtkArray::of<std::int64_t>(std::string, std::span<const std::int64_t>, int);

std::size_t VtkArray::tuples() const { return bytes.size() / type_size(type) / static_cast<std::size_t>(components); }

std::vector<double> VtkArray::as_doubles() const {
  const std::size_t n = bytes.size() / type_size(type);
  std::vector<double> out(n);
  const char* p = bytes.data();
  for (std::size_t i = 0; i < n; ++i) {
    switch (type) {
      case VtkType::float64: {
        double v;
        std::memcpy(&v, p + 8 * i, 8);
        out[i] = v;
        break;
      }
      case VtkType::float32: {
        float v;
        std::memcpy(&v, p + 4 * i, 4);
        out[i] = v;
        break;
      }
      case VtkType::uint8:
        out[i] = static_cast<unsigned char>(p[i]);
        break;
      case VtkType::int64: {
        std::int64_t v;
        std::memcpy(&v, p + 8 * i, 8);
        out[i] = static_cast<double>(v);
        break;
      }
    }
  }
  return out;
}

const VtkArray* VtkPolyData::point_array(std::string_view name) const {
  for (const VtkArray& a : point_data)
    if (a.name == name) return &a;
  return nullptr;
}

void write_vtp(const files::Output& file, const VtkPolyData& d) {
  const std::size_t n = d.points.tuples(), t = d.triangles.size() / 3;
  std::string xml, blocks;
  xml +=
      "<?xml version=\"1.0\"?>\n"
      "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
      "  <PolyData>\n    <FieldData>\n";
  add_array(xml, blocks, VtkArray::of<double>("TimeValue", std::span(&d.time, 1)), "      ");
  char buf[200];
  std::snprintf(buf, sizeof buf,
                "    </FieldData>\n    <Piece NumberOfPoints=\"%zu\" NumberOfVerts=\"0\" NumberOfLines=\"0\" "
                "NumberOfStrips=\"0\" NumberOfPolys=\"%zu\">\n      <PointData>\n",
                n, t);
  xml += buf;
  for (const VtkArray& a : d.point_data) add_array(xml, blocks, a, "        ");
  xml += "      </PointData>\n      <CellData>\n";
  for (const VtkArray& a : d.cell_data) add_array(xml, blocks, a, "        ");
  xml += "      </CellData>\n      <Points>\n";
  add_array(xml, blocks, d.points, "        ");
  xml += "      </Points>\n      <Polys>\n";
  std::vector<std::int64_t> connectivity(d.triangles.begin(), d.triangles.end()), offsets(t);
  for (std::size_t k = 0; k < t; ++k) offsets[k] = static_cast<std::int64_t>(3 * (k + 1));
  add_array(xml, blocks, VtkArray::of<std::int64_t>("connectivity", connectivity), "        ");
  add_array(xml, blocks, VtkArray::of<std::int64_t>("offsets", offsets), "        ");
  xml += "      </Polys>\n    </Piece>\n  </PolyData>\n  <AppendedData encoding=\"raw\">\n   _";
  xml += blocks;
  xml += "\n  </AppendedData>\n</VTKFile>\n";
  file.write_atomic(xml);
}

VtkPolyData read_vtp(const std::filesystem::path& file) { return parse_vtp(files::read_file(file), file); }

// long: one check after the other, each with its message
VtkPolyData parse_vtp(std::string_view bytes, const std::filesystem::path& file) {
  Reader r{bytes, file};
  const std::size_t root = bytes.find("<VTKFile");
  if (root == std::string_view::npos || attribute(bytes, root, "type") != "PolyData") r.fail("not a VTK PolyData file");
  if (attribute(bytes, root, "byte_order") != "LittleEndian") r.fail("byte_order is not LittleEndian");
  if (attribute(bytes, root, "header_type") != "UInt64") r.fail("header_type is not UInt64");
  const std::size_t appended = bytes.find("<AppendedData");
  if (appended == std::string_view::npos || attribute(bytes, appended, "encoding") != "raw")
    r.fail("no raw AppendedData section");
  r.data_start = bytes.find('_', appended);
  if (r.data_start == std::string_view::npos) r.fail("AppendedData has no '_' before its data");
  ++r.data_start;
  // Elements are looked for in the XML before the binary data; their blocks are read after it.
  const std::string_view head = bytes.substr(0, appended);
  const Reader& h = r;
  VtkPolyData d;
  const std::size_t piece = head.find("<Piece");
  if (piece == std::string_view::npos) r.fail("no Piece");
  const auto points =
      static_cast<std::size_t>(number(attribute(head, piece, "NumberOfPoints"), file, "NumberOfPoints"));
  const auto polys = static_cast<std::size_t>(number(attribute(head, piece, "NumberOfPolys"), file, "NumberOfPolys"));
  if (const std::size_t fd = head.find("<FieldData"); fd != std::string_view::npos)
    for (const VtkArray& a : h.arrays_in(fd, "</FieldData>"))
      if (a.name == "TimeValue" && !a.bytes.empty()) d.time = a.as_doubles()[0];
  if (const std::size_t pd = head.find("<PointData"); pd != std::string_view::npos)
    d.point_data = h.arrays_in(pd, "</PointData>");
  if (const std::size_t cd = head.find("<CellData"); cd != std::string_view::npos)
    d.cell_data = h.arrays_in(cd, "</CellData>");
  const std::size_t pts = head.find("<Points");
  if (pts == std::string_view::npos) r.fail("no Points");
  d.points = h.array_at(head.find("<DataArray", pts));
  if (d.points.components != 3 || d.points.tuples() != points) r.fail("Points do not hold NumberOfPoints 3-vectors");
  for (const VtkArray& a : d.point_data)
    if (a.tuples() != points) r.fail("point array '" + a.name + "' does not hold one tuple a point");
  const std::size_t polys_at = head.find("<Polys");
  std::vector<VtkArray> cells =
      polys_at == std::string_view::npos ? std::vector<VtkArray>{} : h.arrays_in(polys_at, "</Polys>");
  if (polys > 0 && cells.size() != 2) r.fail("Polys lack their connectivity and offsets");
  if (polys > 0) {
    const std::vector<double> conn = cells[0].as_doubles(), offs = cells[1].as_doubles();
    if (conn.size() != 3 * polys || offs.size() != polys) r.fail("Polys are not NumberOfPolys triangles");
    for (std::size_t k = 0; k < polys; ++k)
      if (offs[k] != double(3 * (k + 1))) r.fail("polygon " + std::to_string(k) + " is not a triangle");
    d.triangles.reserve(conn.size());
    for (double c : conn) {
      if (c < 0 || c >= double(points)) r.fail("a triangle names a point that is not in the file");
      d.triangles.push_back(static_cast<std::uint32_t>(c));
    }
  }
  return d;
}

void write_pvd(const files::Output& file, std::span<const PvdEntry> entries) {
  std::string xml =
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
      "  <Collection>\n";
  char buf[512];
  for (const PvdEntry& e : entries) {
    std::snprintf(buf, sizeof buf, "    <DataSet timestep=\"%.17g\" group=\"\" part=\"%d\" file=\"%s\"/>\n", e.time,
                  e.part, e.file.c_str());
    xml += buf;
  }
  xml += "  </Collection>\n</VTKFile>\n";
  file.write_atomic(xml);
}

std::vector<PvdEntry> read_pvd(const std::filesystem::path& file) { return parse_pvd(files::read_file(file), file); }

std::vector<PvdEntry> parse_pvd(std::string_view xml, const std::filesystem::path& file) {
  if (xml.find("<VTKFile type=\"Collection\"") == std::string_view::npos)
    throw InputError(file.string() + ": not a VTK collection (.pvd) file");
  std::vector<PvdEntry> out;
  for (std::size_t at = xml.find("<DataSet"); at != std::string_view::npos; at = xml.find("<DataSet", at + 1)) {
    PvdEntry e;
    const std::string t = attribute(xml, at, "timestep");
    char* end = nullptr;
    e.time = std::strtod(t.c_str(), &end);
    if (t.empty() || *end != '\0')
      throw InputError(file.string() + ": DataSet " + std::to_string(out.size()) + " has timestep '" + t + "'");
    const std::string part = attribute(xml, at, "part");
    e.part = part.empty() ? 0 : static_cast<int>(number(part, file, "part"));
    e.file = attribute(xml, at, "file");
    if (e.file.empty()) throw InputError(file.string() + ": DataSet " + std::to_string(out.size()) + " names no file");
    out.push_back(std::move(e));
  }
  return out;
}

}  // namespace softlab::run
