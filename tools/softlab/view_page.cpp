// SPDX-License-Identifier: MIT
#include "view_page.hpp"

#include "core/activity.hpp"
#include "core/data_dir.hpp"
#include "core/files.hpp"
#include "core/limits.hpp"
#include "core/types.hpp"
#include "lab/sweep_files.hpp"
#include "run/frame_table.hpp"
#include "run/vtk_files.hpp"
#include "solver/mesh/mesh_io.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <sstream>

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

// obj[key] when obj is an object and that is a string, else `fallback`: a hostile run.json's
// numbers where names belong are not a crash.
std::string text_of(const Json& obj, const char* key, const char* fallback) {
  if (!obj.is_object()) return fallback;
  const auto it = obj.find(key);
  return it != obj.end() && it->is_string() ? it->get<std::string>() : fallback;
}

Json read_json(const fs::path& file) {
  try {
    Json j = Json::parse(files::read_file(file));
    if (!j.is_object()) throw InputError(file.string() + ": not a JSON object");
    return j;
  } catch (const Json::exception& e) {
    throw InputError(file.string() + ": not valid JSON (" + e.what() + ")");
  }
}

void copy_assets(const fs::path& assets, const files::Folder& dir) {
  const fs::path npm = assets / "node_modules";
  const std::pair<fs::path, fs::path> files[] = {
      {assets / "index.html", "index.html"},
      {assets / "viewer.js", "lib/viewer.js"},
      {assets / "viewer.css", "lib/viewer.css"},
      {npm / "three/build/three.min.js", "lib/three.min.js"},
      {npm / "three/LICENSE", "lib/three.LICENSE"},
      {npm / "uplot/dist/uPlot.iife.min.js", "lib/uPlot.iife.min.js"},
      {npm / "uplot/dist/uPlot.min.css", "lib/uPlot.min.css"},
      {npm / "uplot/LICENSE", "lib/uPlot.LICENSE"},
  };
  const files::Folder lib = dir.sub("lib");  // never through a link planted as DIR/lib
  for (const auto& [from, to] : files) {
    if (!fs::is_regular_file(from))
      throw InputError(from.string() +
                       ": missing; the viewer's libraries are installed by tools/install-deps.sh "
                       "(npm ci --prefix " +
                       assets.string() + ")");
    const std::string name = to.filename().string();
    files::Output::in(to.has_parent_path() ? lib : dir, name).write_atomic(files::read_file(from));
  }
}

// `name`, a path that a file of the folder gives (run.json, run.pvd), resolved inside `root`:
// links resolved, so that neither "../" nor a link can name a file outside. InputError naming
// `what` and the file otherwise.
fs::path inside(const fs::path& root, const fs::path& dir, const std::string& name, const std::string& what) {
  std::error_code ec;
  const fs::path base = fs::canonical(root, ec);
  const fs::path p = ec ? fs::path() : fs::weakly_canonical(dir / name, ec);
  if (!ec && !name.empty() && fs::path(name).is_relative()) {
    const auto [end, rest] = std::mismatch(base.begin(), base.end(), p.begin(), p.end());
    if (end == base.end()) return p;
  }
  throw InputError(what + ": '" + name.substr(0, 200) + "' lies outside " + root.string() +
                   "; softlab view reads only files inside the folder it shows");
}

// The CSV that run.json names: a file inside the folder shown, or a softlab frame CSV beside it
// (`softlab run --csv X --frames-out DIR` puts it there), known by its header. Nothing else on
// the machine can be read into the page. Empty when it is neither.
fs::path run_csv(const fs::path& root, const fs::path& dir, const std::string& name, const fs::path& meta_file) {
  try {
    return inside(root, dir, name, meta_file.string() + ": csv");
  } catch (const InputError&) {
  }
  std::error_code ec;
  const fs::path p = fs::weakly_canonical(dir / name, ec);
  if (!ec && p.extension() == ".csv" && fs::is_regular_file(p, ec)) {
    const std::string text = files::read_file(p);
    std::istringstream in(text);
    std::string line;
    while (std::getline(in, line) && line.starts_with("#")) {
    }
    if (line == frame_csv_header()) return p;
  }
  std::fprintf(stderr,
               "softlab view: %s: csv '%s' is neither inside %s nor a softlab frame CSV; the page has no plot\n",
               meta_file.string().c_str(), name.substr(0, 200).c_str(), root.string().c_str());
  return {};
}

// The run's CSV as columns (the `# key: value` lines skipped); null when there is none.
Json read_csv_columns(const fs::path& file) {
  if (file.empty()) return nullptr;
  if (!fs::is_regular_file(file)) {
    std::fprintf(stderr, "softlab view: %s: no CSV there; the page has no plot\n", file.string().c_str());
    return nullptr;
  }
  std::istringstream in(files::read_file(file));
  std::string line;
  while (std::getline(in, line) && line.starts_with("#")) {
  }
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
Json pack_body(const files::Folder& dir, const std::vector<std::string>& frame_files, const Json& spec) {
  std::string positions, triangles;
  std::map<std::string, std::pair<std::string, bool>> arrays;  // name: bytes, uint8?
  std::vector<std::string> order;
  std::size_t points = 0;
  for (std::size_t f = 0; f < frame_files.size(); ++f) {
    const fs::path file = dir / frame_files[f];
    const VtkPolyData d = parse_vtp(dir.read(frame_files[f]), file);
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
        if (u8)
          it->second.first.push_back(static_cast<char>(a.bytes[i]));
        else if (vector)
          append_bytes(it->second.first, static_cast<float>(std::hypot(v[3 * i], v[3 * i + 1], v[3 * i + 2])));
        else
          append_bytes(it->second.first, static_cast<float>(v[i]));
      }
    }
  }
  Json out{{"name", text_of(spec, "name", "body")},
           {"points", points},
           {"triangles", base64(triangles)},
           {"positions", base64(positions)},
           {"arrays", Json::array()}};
  for (const std::string& name : order) {
    const auto& [bytes, u8] = arrays[name];
    if (bytes.size() != frame_files.size() * points * (u8 ? 1 : 4))
      throw InputError((dir / frame_files.back()).string() + ": array '" + name + "' is missing from some frames");
    out["arrays"].push_back({{"name", name}, {"type", u8 ? "u8" : "f32"}, {"values", base64(bytes)}});
  }
  return out;
}

// The bytes one frame of these bodies adds to the page (base64 of float32 positions and arrays),
// from each body's first frame.
double page_bytes_per_frame(const files::Folder& dir, const std::vector<std::vector<std::string>>& frame_files) {
  double bytes = 0;
  for (const auto& body : frame_files) {
    if (body.empty()) continue;
    const VtkPolyData d = parse_vtp(dir.read(body.front()), dir / body.front());
    double per_point = 12;
    for (const VtkArray& a : d.point_data)
      per_point += a.type == VtkType::uint8 && a.components == 1 ? 1 : (a.components == 1 || a.components == 3 ? 4 : 0);
    bytes += per_point * static_cast<double>(d.points.tuples());
  }
  return bytes * 4 / 3;
}

// A plain name of a file in the frames folder, as softlab writes them; anything else is refused.
std::string file_of_folder(const Json& value, const std::string& fallback, const fs::path& where, const char* what) {
  const std::string name = value.is_string() ? value.get<std::string>() : fallback;
  if (name.empty() || name == "." || name == ".." || name.find('/') != std::string::npos ||
      name.find('\0') != std::string::npos)
    throw InputError(where.string() + ": " + what + " '" + name.substr(0, 200) +
                     "' is not a file of the folder (softlab view reads only files inside the folder it shows)");
  return name;
}

Json pack_colliders(const VtkPolyData& d, const Json& colliders) {
  std::string pos, tri, which;
  for (double x : d.points.as_doubles()) append_bytes(pos, static_cast<float>(x));
  for (std::uint32_t t : d.triangles) append_bytes(tri, t);
  const VtkArray* cell = d.cell_data.empty() ? nullptr : &d.cell_data[0];
  if (!cell || cell->tuples() != d.triangles.size() / 3) throw InputError("colliders.vtp: no 'collider' cell array");
  for (double c : cell->as_doubles()) append_bytes(which, static_cast<std::uint32_t>(c));
  Json types = Json::array();
  if (colliders.is_array())
    for (const Json& c : colliders) types.push_back(text_of(c, "type", ""));
  return {{"positions", base64(pos)}, {"triangles", base64(tri)}, {"which", base64(which)}, {"types", types}};
}

}  // namespace

fs::path view_assets() { return view_dir(); }

namespace {

// long: the page's parts, read and checked one after the other
std::string pack_run_page(const fs::path& dir, const fs::path& root, std::size_t& frames_packed) {
  const fs::path meta_file = dir / "run.json";
  if (!fs::is_regular_file(meta_file))
    throw InputError(dir.string() + ": no run.json; write the frames with --frames-out DIR --format vtp");
  const files::Folder folder = files::Folder::user(dir);
  const Json meta = read_json(meta_file);
  const std::string series = file_of_folder(meta.value("series", Json()), "run.pvd", meta_file, "series");
  const std::vector<PvdEntry> entries = parse_pvd(folder.read(series), dir / series);
  const std::size_t bodies = meta.contains("bodies") && meta["bodies"].is_array() ? meta["bodies"].size() : 0;
  std::vector<std::vector<std::string>> frame_files(bodies);
  std::vector<Json> all_frames;
  for (const PvdEntry& e : entries) {
    if (e.part < 0 || std::size_t(e.part) >= bodies)
      throw InputError((dir / series).string() + ": part " + std::to_string(e.part) + " is not a body of run.json");
    frame_files[std::size_t(e.part)].push_back(file_of_folder(e.file, "", dir / series, "DataSet file"));
    if (e.part != 0) continue;
    long long frame = 0;
    if (std::sscanf(e.file.c_str(), "frame_%lld_body", &frame) != 1) frame = static_cast<long long>(all_frames.size());
    all_frames.push_back({{"frame", frame}, {"time", e.time}});
  }
  if (all_frames.empty()) throw InputError((dir / series).string() + ": no frames");
  for (std::size_t k = 0; k < bodies; ++k)
    if (frame_files[k].size() != all_frames.size())
      throw InputError((dir / series).string() + ": body " + std::to_string(k) + " has " +
                       std::to_string(frame_files[k].size()) + " frames, body 0 " + std::to_string(all_frames.size()));
  // The page's size is known before it is packed: past the page limits, every k-th frame is kept.
  const double per_frame = page_bytes_per_frame(folder, frame_files);
  if (per_frame > limit(LimitKind::page_bytes))
    throw InputError(dir.string() + ": one frame takes " + std::to_string(static_cast<long long>(per_frame / 1e6)) +
                     " MB of the page, more than its limit of " +
                     std::to_string(static_cast<long long>(limit(LimitKind::page_bytes) / 1e6)) + " MB (" +
                     limit_hint(LimitKind::page_bytes) + ")");
  const double fit =
      std::min(limit(LimitKind::page_frames), std::floor(limit(LimitKind::page_bytes) / std::max(per_frame, 1.0)));
  const std::size_t stride =
      static_cast<std::size_t>(std::ceil(static_cast<double>(all_frames.size()) / std::max(fit, 1.0)));
  Json frames = Json::array();
  for (std::size_t f = 0; f < all_frames.size(); f += stride) frames.push_back(all_frames[f]);
  if (stride > 1) {
    for (auto& body : frame_files) {
      std::vector<std::string> kept;
      for (std::size_t f = 0; f < body.size(); f += stride) kept.push_back(body[f]);
      body = std::move(kept);
    }
    std::fprintf(
        stderr,
        "softlab view: %s: %zu frames do not fit the page (at most %.0f frames and %.0f MB): every %zu-th frame "
        "is shown, %zu in all (--limit page_frames=N and page_bytes=N keep more)\n",
        dir.string().c_str(), all_frames.size(), limit(LimitKind::page_frames), limit(LimitKind::page_bytes) / 1e6,
        stride, frames.size());
  }
  Json run{{"meta", meta}, {"frames", frames}, {"bodies", Json::array()}, {"colliders", nullptr}, {"csv", nullptr}};
  {
    const Activity doing("packing " + std::to_string(frames.size()) + " frames of " + dir.string());
    for (std::size_t k = 0; k < bodies; ++k)
      run["bodies"].push_back(pack_body(folder, frame_files[k], meta["bodies"][k]));
  }
  if (meta.contains("colliders_file") && meta["colliders_file"].is_string()) {
    const std::string name = file_of_folder(meta["colliders_file"], "", meta_file, "colliders_file");
    run["colliders"] = pack_colliders(parse_vtp(folder.read(name), dir / name),
                                      meta.contains("colliders") ? meta["colliders"] : Json::array());
  }
  if (meta.contains("csv") && meta["csv"].is_string())
    run["csv"] = read_csv_columns(run_csv(root, dir, meta["csv"].get<std::string>(), meta_file));
  frames_packed = frames.size();
  return "window.SOFTLAB_RUN = " + run.dump(-1, ' ', false, Json::error_handler_t::replace) + ";\n";
}

}  // namespace

std::string pack_run(const fs::path& dir, const fs::path& root, std::size_t& frames_packed) {
  try {
    return pack_run_page(dir, root, frames_packed);
  } catch (const Json::exception& e) {  // a value of another type than softlab writes
    throw InputError((dir / "run.json").string() + ": " + e.what());
  }
}

PageInfo write_run_page(const fs::path& dir, const fs::path& assets, const fs::path& root) {
  std::size_t frames = 0;
  const std::string js = pack_run(dir, root, frames);
  const files::Folder folder = files::Folder::user(dir);
  copy_assets(assets, folder);
  files::Output::in(folder.sub("data"), "run.js").write_atomic(js);
  return {dir / "index.html", frames, 0, js.size()};
}

}  // namespace softlab::cli
