#include "lab/sweep_files.hpp"

#include "run/csv.hpp"

#include <algorithm>
#include <fstream>
#include <map>
#include <ostream>
#include <sstream>

namespace softlab::lab {

namespace fs = std::filesystem;

namespace {

std::string slurp(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string() + ": cannot be read");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::size_t column(const std::vector<std::string>& header, const std::string& name, const fs::path& file) {
  const auto it = std::find(header.begin(), header.end(), name);
  if (it == header.end()) throw InputError(file.string() + ": not a sweep summary (no column '" + name + "')");
  return static_cast<std::size_t>(it - header.begin());
}

// The number of data rows of a run CSV (lines after the header, not "#"), or -1 when its last
// line has no newline: a file cut off mid-row.
long data_rows(const std::string& text) {
  if (!text.empty() && text.back() != '\n') return -1;
  long rows = 0;
  bool header = false;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    if (!header) header = true;
    else ++rows;
  }
  return rows;
}

bool whole_json(const fs::path& file) {
  std::error_code ec;
  if (!fs::exists(file, ec)) return false;
  const std::string text = slurp(file);
  const auto last = text.find_last_not_of(" \n\r\t");
  return last != std::string::npos && text[0] == '{' && text[last] == '}';
}

}  // namespace

std::vector<std::string> csv_fields(const std::string& row) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (std::size_t i = 0; i < row.size(); ++i) {
    const char c = row[i];
    if (quoted) {
      if (c == '"' && i + 1 < row.size() && row[i + 1] == '"') out.back() += '"', ++i;
      else if (c == '"') quoted = false;
      else out.back() += c;
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      out.emplace_back();
    } else {
      out.back() += c;
    }
  }
  return out;
}

SummaryFile read_summary(const fs::path& file) {
  const std::string text = slurp(file);
  SummaryFile s;
  std::size_t pos = 0, columns = 0;
  while (pos < text.size()) {
    const std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) break;  // a row cut off by a kill: not trusted
    const std::string line = text.substr(pos, end - pos);
    pos = end + 1;
    if (line.rfind("# ", 0) == 0 && s.header.empty()) {
      s.context.push_back(line);
    } else if (s.header.empty()) {
      if (line.rfind("run,", 0) != 0) throw InputError(file.string() + ": not a sweep summary (header '" + line + "')");
      s.header = line;
      columns = csv_fields(line).size();
    } else if (csv_fields(line).size() == columns) {
      try {
        s.rows.push_back({static_cast<std::size_t>(std::stoull(line.substr(0, line.find(',')))), line});
      } catch (const std::exception&) {
        throw InputError(file.string() + ": a row without a run number: '" + line + "'");
      }
    }
  }
  if (s.header.empty()) throw InputError(file.string() + ": not a sweep summary (no header line)");
  return s;
}

std::string summary_name(std::size_t shard, std::size_t shards) {
  if (shards <= 1) return "summary.csv";
  return "summary.shard-" + std::to_string(shard) + "-of-" + std::to_string(shards) + ".csv";
}

bool run_complete(const std::string& header, const std::string& row, const fs::path& dir, std::string& why) {
  const std::vector<std::string> h = csv_fields(header), f = csv_fields(row);
  const fs::path summary = dir / "summary.csv";
  const std::string status = f[column(h, "status", summary)];
  if (status == "interrupted") {
    why = "it was interrupted";
    return false;
  }
  const fs::path csv = dir / f[column(h, "csv", summary)];
  std::error_code ec;
  if (!fs::exists(csv, ec)) {
    why = csv.filename().string() + " is missing";
    return false;
  }
  const long rows = data_rows(slurp(csv));
  const long want = std::stol(f[column(h, "frames_done", summary)]) + 1;
  if (rows != want) {
    why = csv.filename().string() + (rows < 0 ? " ends mid-row" : " holds " + std::to_string(rows) + " of " +
                                                                    std::to_string(want) + " rows");
    return false;
  }
  if (!whole_json(dir / (csv.stem().string() + ".summary.json"))) {
    why = csv.stem().string() + ".summary.json is missing or cut off";
    return false;
  }
  return true;
}

std::size_t merge_sweeps(const std::vector<fs::path>& dirs, const fs::path& out, std::ostream& log) {
  std::vector<fs::path> files;
  for (const fs::path& d : dirs) {
    std::error_code ec;
    if (!fs::is_directory(d, ec)) throw InputError("--merge " + d.string() + ": not a folder");
    std::vector<fs::path> here;
    for (const auto& e : fs::directory_iterator(d)) {
      const std::string name = e.path().filename().string();
      if (name == "summary.csv" || (name.rfind("summary.shard-", 0) == 0 && e.path().extension() == ".csv"))
        here.push_back(e.path());
    }
    if (here.empty()) throw InputError("--merge " + d.string() + ": no summary.csv or summary.shard-*.csv in it");
    std::sort(here.begin(), here.end());
    files.insert(files.end(), here.begin(), here.end());
  }
  std::vector<std::string> context;
  std::string header;
  std::map<std::size_t, std::pair<std::string, fs::path>> rows;  // run → row, its folder
  for (const fs::path& file : files) {
    const SummaryFile s = read_summary(file);
    std::vector<std::string> ctx;
    for (const std::string& c : s.context)
      if (c.rfind("# shard: ", 0) != 0) ctx.push_back(c);
    if (header.empty()) header = s.header, context = ctx;
    else if (s.header != header || ctx != context)
      throw InputError("--merge: " + file.string() + " is of another sweep than " + files.front().string() +
                       " (its header or # lines differ)");
    for (const SummaryRow& r : s.rows) {
      std::string why;
      if (run_complete(s.header, r.text, file.parent_path(), why)) rows.emplace(r.run, std::pair{r.text, file.parent_path()});
    }
  }
  std::size_t runs = 0;
  for (const std::string& c : context)
    if (c.rfind("# runs: ", 0) == 0) runs = std::stoul(c.substr(8));
  std::string missing;
  for (std::size_t k = 0; k < runs; ++k)
    if (!rows.count(k)) missing += (missing.empty() ? "" : ", ") + std::to_string(k);
  if (!missing.empty())
    throw InputError("--merge: run(s) " + missing + " of " + std::to_string(runs) +
                     " are missing or incomplete; finish their shards with --resume, then merge again");
  fs::create_directories(out);
  const std::vector<std::string> h = csv_fields(header);
  const std::size_t csv_column = column(h, "csv", files.front());
  for (const auto& [run, row_dir] : rows) {
    const auto& [row, dir] = row_dir;
    if (fs::equivalent(dir, out)) continue;
    const fs::path csv = dir / csv_fields(row)[csv_column];
    fs::copy_file(csv, out / csv.filename(), fs::copy_options::overwrite_existing);
    const fs::path json = dir / (csv.stem().string() + ".summary.json");
    fs::copy_file(json, out / json.filename(), fs::copy_options::overwrite_existing);
  }
  CsvFile::Context ctx;
  for (const std::string& c : context) {
    const auto colon = c.find(": ");
    ctx.emplace_back(c.substr(2, colon - 2), c.substr(colon + 2));
  }
  CsvFile summary(out / "summary.csv", header, ctx);
  for (const auto& [run, row_dir] : rows) summary.row(row_dir.first);
  summary.close();
  log << "merge: " << rows.size() << " run(s) from " << files.size() << " summary file(s) -> "
      << (out / "summary.csv").string() << "\n";
  return rows.size();
}

}  // namespace softlab::lab
