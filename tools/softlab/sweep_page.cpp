// SPDX-License-Identifier: MIT
// The page of a sweep's summary.csv (view_page.hpp), each run linked to its frames' page.
#include "core/errors.hpp"
#include "core/files.hpp"
#include "lab/sweep_files.hpp"
#include "view_page.hpp"

#include <nlohmann/json.hpp>

#include <map>
#include <sstream>
#include <string>

namespace softlab::cli {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;
using lab::csv_fields;

namespace {

std::string html_escaped(std::string_view s) {
  std::string out;
  for (char c : s) {
    if (c == '<')
      out += "&lt;";
    else if (c == '>')
      out += "&gt;";
    else if (c == '&')
      out += "&amp;";
    else if (c == '"')
      out += "&quot;";
    else
      out += c;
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
    Json meta;
    try {
      meta = Json::parse(files::read_file(it->path()));
    } catch (const Json::exception&) {
      continue;  // not a run's: write_run_page would say why, were it linked
    }
    if (!meta.contains("csv") || !meta["csv"].is_string()) continue;
    const fs::path csv = it->path().parent_path() / meta["csv"].get<std::string>();
    std::error_code same;
    if (fs::equivalent(csv.parent_path(), dir, same)) out[csv.filename().string()] = it->path().parent_path();
  }
  return out;
}

}  // namespace

// long: the page is one table written top to bottom
PageInfo write_sweep_page(const fs::path& dir, const fs::path& assets) {
  const fs::path summary = dir / "summary.csv";
  if (!fs::is_regular_file(summary))
    throw InputError(dir.string() + ": neither a run's frames folder (run.json) nor a sweep's output (summary.csv)");
  const files::Folder folder = files::Folder::user(dir);
  const std::map<std::string, fs::path> folders = frames_folders(dir);
  std::istringstream in(folder.read("summary.csv"));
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
        write_run_page(it->second, assets, dir);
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
  files::Output::in(folder.sub("lib"), "viewer.css").write_atomic(files::read_file(assets / "viewer.css"));
  std::string page =
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>softlab sweep</title>\n"
      "<link rel=\"stylesheet\" href=\"lib/viewer.css\">\n</head>\n<body>\n<header><h1>softlab sweep</h1>"
      "<span id=\"subtitle\">";
  page.append(std::to_string(info.frames)).append(" runs, ").append(std::to_string(info.linked));
  page.append(" with frames</span></header>\n<main>\n<p>").append(context).append("</p>\n<table class=\"runs\">\n");
  page.append(head).append(rows).append("</table>\n</main>\n</body>\n</html>\n");
  files::Output::in(folder, "index.html").write_atomic(page);
  return info;
}

}  // namespace softlab::cli
