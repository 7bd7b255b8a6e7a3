#include "view_page.hpp"

#include "lab/sweep_files.hpp"
#include "neighbors/types.hpp"
#include "run/vtk_files.hpp"
#include "solver/mesh/mesh_io.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <sstream>

#ifndef SOFTLAB_VIEW_DIR
#define SOFTLAB_VIEW_DIR "tools/view"
#endif

namespace softlab::cli {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;
using lab::csv_fields;

namespace {

std::string base64(std::string_view in) {
  static constexpr char kDigits[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((in.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < in.size(); i += 3) {
    const unsigned v = (unsigned char)in[i] << 16 | (unsigned char)in[i + 1] << 8 | (unsigned char)in[i + 2];
    out += {kDigits[v >> 18], kDigits[v >> 12 & 63], kDigits[v >> 6 & 63], kDigits[v & 63]};
  }
  if (i + 1 == in.size()) {
    const unsigned v = (unsigned char)in[i] << 16;
    out += {kDigits[v >> 18], kDigits[v >> 12 & 63], '=', '='};
  } else if (i + 2 == in.size()) {
    const unsigned v = (unsigned char)in[i] << 16 | (unsigned char)in[i + 1] << 8;
    out += {kDigits[v >> 18], kDigits[v >> 12 & 63], kDigits[v >> 6 & 63], '='};
  }
  return out;
}

template <class T>
void append_bytes(std::string& out, const T& value) {
  out.append(reinterpret_cast<const char*>(&value), sizeof value);
}

Json read_json(const fs::path& file) {
  try {
    return Json::parse(read_file_bytes(file));
  } catch (const Json::exception& e) {
    throw InputError(file.string() + ": not valid JSON (" + e.what() + ")");
  }
}

void copy_assets(const fs::path& assets, const fs::path& dir) {
  const fs::path npm = assets / "node_modules";
  const std::pair<fs::path, fs::path> files[] = {
      {assets / "index.html", dir / "index.html"},
      {assets / "viewer.js", dir / "lib/viewer.js"},
      {assets / "viewer.css", dir / "lib/viewer.css"},
      {npm / "three/build/three.min.js", dir / "lib/three.min.js"},
      {npm / "three/LICENSE", dir / "lib/three.LICENSE"},
      {npm / "uplot/dist/uPlot.iife.min.js", dir / "lib/uPlot.iife.min.js"},
      {npm / "uplot/dist/uPlot.min.css", dir / "lib/uPlot.min.css"},
      {npm / "uplot/LICENSE", dir / "lib/uPlot.LICENSE"},
  };
  std::error_code ec;
  fs::create_directories(dir / "lib", ec);
  if (ec) throw IoError((dir / "lib").string() + ": cannot be created (" + ec.message() + ")");
  for (const auto& [from, to] : files) {
    if (!fs::is_regular_file(from))
      throw InputError(from.string() + ": missing; the viewer's libraries are installed by tools/install-deps.sh "
                                       "(npm ci --prefix " + assets.string() + ")");
    write_file_atomic(to, read_file_bytes(from));
  }
}

// The run's CSV as columns (the `# key: value` lines skipped); null when there is none.
Json read_csv_columns(const fs::path& file) {
  if (file.empty() || !fs::is_regular_file(file)) {
    std::fprintf(stderr, "softlab view: %s: no CSV there; the page has no plot\n", file.string().c_str());
    return nullptr;
  }
  std::istringstream in(read_file_bytes(file));
  std::string line;
  while (std::getline(in, line) && line.starts_with("#")) {}
  Json columns = Json::array(), data = Json::array();
  for (const std::string& name : csv_fields(line)) columns.push_back(name), data.push_back(Json::array());
  for (std::size_t row = 1; std::getline(in, line); ++row) {
    const std::vector<std::string> fields = csv_fields(line);
    if (fields.size() != columns.size())
      throw InputError(file.string() + ": row " + std::to_string(row) + " has " + std::to_string(fields.size()) +
                       " fields, the header " + std::to_string(columns.size()));
    for (std::size_t c = 0; c < fields.size(); ++c) {
      char* end = nullptr;
      const double v = std::strtod(fields[c].c_str(), &end);
      data[c].push_back(end != fields[c].c_str() && std::isfinite(v) ? Json(v) : Json(nullptr));
    }
  }
  return Json{{"columns", columns}, {"data", data}};
}

// One body's frames packed for the page: positions and each per-point array, frame after frame.
Json pack_body(const fs::path& dir, const std::vector<std::string>& files, const Json& spec) {
  std::string positions, triangles;
  std::map<std::string, std::pair<std::string, bool>> arrays;  // name: bytes, uint8?
  std::vector<std::string> order;
  std::size_t points = 0;
  for (std::size_t f = 0; f < files.size(); ++f) {
    const fs::path file = dir / files[f];
    const VtkPolyData d = read_vtp(file);
    if (f == 0) {
      points = d.points.tuples();
      for (std::uint32_t t : d.triangles) append_bytes(triangles, t);
    } else if (d.points.tuples() != points) {
      throw InputError(file.string() + ": " + std::to_string(d.points.tuples()) + " points, the first frame " +
                       std::to_string(points));
    }
    for (double x : d.points.as_doubles()) append_bytes(positions, static_cast<float>(x));
    for (const VtkArray& a : d.point_data) {
      const bool vector = a.components == 3, u8 = a.type == VtkType::uint8 && a.components == 1;
      if (!vector && a.components != 1) continue;
      const std::string name = vector ? "|" + a.name + "|" : a.name;
      auto [it, fresh] = arrays.try_emplace(name, std::string(), u8);
      if (fresh && f > 0) throw InputError(file.string() + ": array '" + a.name + "' is not in the first frame");
      if (fresh) order.push_back(name);
      const std::vector<double> v = a.as_doubles();
      for (std::size_t i = 0; i < points; ++i) {
        if (u8) it->second.first.push_back(static_cast<char>(a.bytes[i]));
        else if (vector) append_bytes(it->second.first, static_cast<float>(std::hypot(v[3 * i], v[3 * i + 1], v[3 * i + 2])));
        else append_bytes(it->second.first, static_cast<float>(v[i]));
      }
    }
  }
  Json out{{"name", spec.value("name", "body")}, {"points", points}, {"triangles", base64(triangles)},
           {"positions", base64(positions)}, {"arrays", Json::array()}};
  for (const std::string& name : order) {
    const auto& [bytes, u8] = arrays[name];
    if (bytes.size() != files.size() * points * (u8 ? 1 : 4))
      throw InputError((dir / files.back()).string() + ": array '" + name + "' is missing from some frames");
    out["arrays"].push_back({{"name", name}, {"type", u8 ? "u8" : "f32"}, {"values", base64(bytes)}});
  }
  return out;
}

Json pack_colliders(const fs::path& file, const Json& colliders) {
  const VtkPolyData d = read_vtp(file);
  std::string pos, tri, which;
  for (double x : d.points.as_doubles()) append_bytes(pos, static_cast<float>(x));
  for (std::uint32_t t : d.triangles) append_bytes(tri, t);
  const VtkArray* cell = d.cell_data.empty() ? nullptr : &d.cell_data[0];
  if (!cell || cell->tuples() != d.triangles.size() / 3) throw InputError(file.string() + ": no 'collider' cell array");
  for (double c : cell->as_doubles()) append_bytes(which, static_cast<std::uint32_t>(c));
  Json types = Json::array();
  for (const Json& c : colliders) types.push_back(c.value("type", ""));
  return {{"positions", base64(pos)}, {"triangles", base64(tri)}, {"which", base64(which)}, {"types", types}};
}

std::string html_escaped(std::string_view s) {
  std::string out;
  for (char c : s) {
    if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else if (c == '&') out += "&amp;";
    else if (c == '"') out += "&quot;";
    else out += c;
  }
  return out;
}

// The frames folders below `dir` whose run.json names a CSV in `dir`: CSV file name to folder.
std::map<std::string, fs::path> frames_folders(const fs::path& dir) {
  std::map<std::string, fs::path> out;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::recursive_directory_iterator();
       it.increment(ec)) {
    if (it.depth() > 3) it.disable_recursion_pending();
    if (it->path().filename() != "run.json") continue;
    const Json meta = read_json(it->path());
    if (!meta.contains("csv") || !meta["csv"].is_string()) continue;
    const fs::path csv = it->path().parent_path() / meta["csv"].get<std::string>();
    std::error_code same;
    if (fs::equivalent(csv.parent_path(), dir, same)) out[csv.filename().string()] = it->path().parent_path();
  }
  return out;
}

}  // namespace

fs::path view_assets() {
  if (const char* env = std::getenv("SOFTLAB_VIEW_DIR")) return env;
  return SOFTLAB_VIEW_DIR;
}

PageInfo write_run_page(const fs::path& dir, const fs::path& assets) {
  const fs::path meta_file = dir / "run.json";
  if (!fs::is_regular_file(meta_file))
    throw InputError(dir.string() + ": no run.json; write the frames with --frames-out DIR --format vtp");
  const Json meta = read_json(meta_file);
  const std::vector<PvdEntry> entries = read_pvd(dir / meta.value("series", "run.pvd"));
  const std::size_t bodies = meta.contains("bodies") ? meta["bodies"].size() : 0;
  std::vector<std::vector<std::string>> files(bodies);
  Json frames = Json::array();
  for (const PvdEntry& e : entries) {
    if (e.part < 0 || std::size_t(e.part) >= bodies)
      throw InputError((dir / "run.pvd").string() + ": part " + std::to_string(e.part) + " is not a body of run.json");
    files[std::size_t(e.part)].push_back(e.file);
    if (e.part != 0) continue;
    long long frame = 0;
    if (std::sscanf(e.file.c_str(), "frame_%lld_body", &frame) != 1) frame = static_cast<long long>(frames.size());
    frames.push_back({{"frame", frame}, {"time", e.time}});
  }
  if (frames.empty()) throw InputError((dir / "run.pvd").string() + ": no frames");
  Json run{{"meta", meta}, {"frames", frames}, {"bodies", Json::array()}, {"colliders", nullptr}, {"csv", nullptr}};
  for (std::size_t k = 0; k < bodies; ++k) {
    if (files[k].size() != frames.size())
      throw InputError((dir / "run.pvd").string() + ": body " + std::to_string(k) + " has " +
                       std::to_string(files[k].size()) + " frames, body 0 " + std::to_string(frames.size()));
    run["bodies"].push_back(pack_body(dir, files[k], meta["bodies"][k]));
  }
  if (meta.contains("colliders_file") && meta["colliders_file"].is_string())
    run["colliders"] = pack_colliders(dir / meta["colliders_file"].get<std::string>(), meta["colliders"]);
  if (meta.contains("csv") && meta["csv"].is_string()) run["csv"] = read_csv_columns(dir / meta["csv"].get<std::string>());
  copy_assets(assets, dir);
  std::error_code ec;
  fs::create_directories(dir / "data", ec);
  const fs::path data = dir / "data/run.js";
  write_file_atomic(data, "window.SOFTLAB_RUN = " + run.dump() + ";\n");
  return {dir / "index.html", frames.size(), 0, fs::file_size(data)};
}

// long: the page is one table written top to bottom
PageInfo write_sweep_page(const fs::path& dir, const fs::path& assets) {
  const fs::path summary = dir / "summary.csv";
  if (!fs::is_regular_file(summary))
    throw InputError(dir.string() + ": neither a run's frames folder (run.json) nor a sweep's output (summary.csv)");
  const std::map<std::string, fs::path> folders = frames_folders(dir);
  std::istringstream in(read_file_bytes(summary));
  std::string line, context;
  while (std::getline(in, line) && line.starts_with("#")) context += html_escaped(line.substr(1)) + "<br>\n";
  const std::vector<std::string> header = csv_fields(line);
  std::size_t csv_column = header.size();
  for (std::size_t c = 0; c < header.size(); ++c)
    if (header[c] == "csv") csv_column = c;
  std::string rows;
  PageInfo info{dir / "index.html"};
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    const std::vector<std::string> fields = csv_fields(line);
    std::string link = "<td>no frames</td>";
    if (csv_column < fields.size()) {
      if (const auto it = folders.find(fields[csv_column]); it != folders.end()) {
        write_run_page(it->second, assets);
        const std::string href = fs::relative(it->second / "index.html", dir).generic_string();
        link = "<td><a href=\"" + html_escaped(href) + "\">view</a></td>";
        ++info.linked;
      }
    }
    rows += "<tr>" + link;
    for (const std::string& f : fields) rows.append("<td>").append(html_escaped(f)).append("</td>");
    rows += "</tr>\n";
    ++info.frames;
  }
  std::string head = "<tr><th>page</th>";
  for (const std::string& h : header) head.append("<th>").append(html_escaped(h)).append("</th>");
  head += "</tr>\n";
  std::error_code ec;
  fs::create_directories(dir / "lib", ec);
  write_file_atomic(dir / "lib/viewer.css", read_file_bytes(assets / "viewer.css"));
  std::string page = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>softlab sweep</title>\n"
                     "<link rel=\"stylesheet\" href=\"lib/viewer.css\">\n</head>\n<body>\n<header><h1>softlab sweep</h1>"
                     "<span id=\"subtitle\">";
  page.append(std::to_string(info.frames)).append(" runs, ").append(std::to_string(info.linked));
  page.append(" with frames</span></header>\n<main>\n<p>").append(context).append("</p>\n<table class=\"runs\">\n");
  page.append(head).append(rows).append("</table>\n</main>\n</body>\n</html>\n");
  write_file_atomic(info.page, page);
  return info;
}

}  // namespace softlab::cli
