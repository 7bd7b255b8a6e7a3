// SPDX-License-Identifier: MIT
#include "lab/sweep_files.hpp"

#include "core/locks.hpp"
#include "run/csv.hpp"
#include "run/run_loop.hpp"

#include <algorithm>
#include <charconv>
#include <map>
#include <ostream>
#include <sstream>

namespace softlab::lab {

namespace fs = std::filesystem;

namespace {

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
    if (!header)
      header = true;
    else
      ++rows;
  }
  return rows;
}

bool whole_json(const files::Folder& dir, const std::string& name) {
  if (!dir.has(name)) return false;
  const std::string text = dir.read(name);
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
      if (c == '"' && i + 1 < row.size() && row[i + 1] == '"')
        out.back() += '"', ++i;
      else if (c == '"')
        quoted = false;
      else
        out.back() += c;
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

SummaryFile read_summary(const fs::path& file) { return parse_summary(files::read_file(file), file); }

std::string sweep_difference(const SummaryFile& s, const std::string& header, const std::vector<std::string>& context) {
  for (std::size_t k = 0; k < std::max(s.context.size(), context.size()); ++k) {
    const std::string theirs = k < s.context.size() ? s.context[k] : "(none)";
    const std::string ours = k < context.size() ? context[k] : "(none)";
    if (theirs != ours) return "its line '" + theirs + "' is '" + ours + "' here";
  }
  if (s.header != header) return "its columns differ";
  return {};
}

SummaryFile parse_summary(std::string_view text, const fs::path& file) {
  SummaryFile s;
  std::size_t pos = 0, columns = 0;
  while (pos < text.size()) {
    const std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) break;  // a row cut off by a kill: not trusted
    const std::string line(text.substr(pos, end - pos));
    pos = end + 1;
    if (line.rfind("# ", 0) == 0 && s.header.empty()) {
      s.context.push_back(line);
    } else if (s.header.empty()) {
      if (line.rfind("run,", 0) != 0) throw InputError(file.string() + ": not a sweep summary (header '" + line + "')");
      s.header = line;
      columns = csv_fields(line).size();
    } else if (csv_fields(line).size() == columns) {
      const std::string number = line.substr(0, line.find(','));
      std::size_t run = 0;
      const auto r = std::from_chars(number.data(), number.data() + number.size(), run);
      if (number.empty() || r.ec != std::errc() || r.ptr != number.data() + number.size())
        throw InputError(file.string() + ": a row without a run number: '" + line.substr(0, 200) + "'");
      s.rows.push_back({run, line});
    }
  }
  if (s.header.empty()) throw InputError(file.string() + ": not a sweep summary (no header line)");
  return s;
}

std::string summary_name(std::size_t shard, std::size_t shards) {
  if (shards <= 1) return "summary.csv";
  return "summary.shard-" + std::to_string(shard) + "-of-" + std::to_string(shards) + ".csv";
}

bool run_complete(const std::string& header, const std::string& row, const files::Folder& dir, std::string& why) {
  const std::vector<std::string> h = csv_fields(header), f = csv_fields(row);
  const fs::path summary = dir / "summary.csv";
  const std::string status = f[column(h, "status", summary)];
  if (status == kInterrupted) {
    why = "it was interrupted";
    return false;
  }
  const std::string csv = f[column(h, "csv", summary)];
  if (fs::path(csv).filename() != csv || csv.empty() || csv == "." || csv == "..") {
    why = "its csv field '" + csv.substr(0, 100) + "' is not a file name in the folder";
    return false;
  }
  if (!dir.has(csv)) {
    why = csv + " is missing";
    return false;
  }
  const long rows = data_rows(dir.read(csv));
  long want = 0;
  const std::string& done = f[column(h, "frames_done", summary)];
  if (std::from_chars(done.data(), done.data() + done.size(), want).ec != std::errc() || want < 0) {
    why = "its frames_done '" + done.substr(0, 40) + "' is not a count";
    return false;
  }
  ++want;
  if (rows != want) {
    why =
        csv + (rows < 0 ? " ends mid-row" : " holds " + std::to_string(rows) + " of " + std::to_string(want) + " rows");
    return false;
  }
  const std::string json = fs::path(csv).stem().string() + ".summary.json";
  if (!whole_json(dir, json)) {
    why = json + " is missing or cut off";
    return false;
  }
  return true;
}

namespace {

// The summary files of `d`: summary.csv and summary.shard-*.csv, in name order.
std::vector<fs::path> summaries_in(const fs::path& d) {
  std::error_code ec;
  if (!fs::is_directory(d, ec)) throw InputError("--merge " + d.string() + ": not a folder");
  std::vector<fs::path> here;
  for (auto it = fs::directory_iterator(d, ec); !ec && it != fs::directory_iterator(); it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name == "summary.csv" || (name.rfind("summary.shard-", 0) == 0 && it->path().extension() == ".csv"))
      here.push_back(it->path());
  }
  if (ec) throw InputError("--merge " + d.string() + ": cannot be listed (" + ec.message() + ")");
  if (here.empty()) throw InputError("--merge " + d.string() + ": no summary.csv or summary.shard-*.csv in it");
  std::sort(here.begin(), here.end());
  return here;
}

// The "# runs: N" of a summary's context; InputError when it is missing or not a count.
std::size_t runs_of(const std::vector<std::string>& context, const fs::path& file) {
  for (const std::string& c : context)
    if (c.rfind("# runs: ", 0) == 0) {
      std::size_t runs = 0;
      const char* first = c.data() + 8;
      const auto r = std::from_chars(first, c.data() + c.size(), runs);
      if (r.ec == std::errc() && r.ptr == c.data() + c.size()) return runs;
    }
  throw InputError(file.string() + ": not a sweep summary (no '# runs: N' line)");
}

}  // namespace

std::size_t merge_sweeps(const std::vector<fs::path>& dirs, const fs::path& out, std::ostream& log) {
  std::vector<fs::path> files;
  for (const fs::path& d : dirs)
    for (fs::path& f : summaries_in(d)) files.push_back(std::move(f));
  const files::Folder into = files::Folder::user(out);
  const files::FolderLock lock(into, "sweep or merge");  // no sweep may write there meanwhile
  std::vector<std::string> context;
  std::string header;
  std::size_t runs = 0;
  std::map<std::size_t, std::pair<std::string, fs::path>> rows;  // run → row, its folder
  for (const fs::path& file : files) {
    const SummaryFile s = read_summary(file);
    std::vector<std::string> ctx;
    for (const std::string& c : s.context)
      if (c.rfind("# shard: ", 0) != 0) ctx.push_back(c);
    if (header.empty()) {
      header = s.header, context = ctx;
      runs = runs_of(context, file);
    } else if (const std::string why = sweep_difference({ctx, s.header, {}}, header, context); !why.empty()) {
      throw InputError("--merge: " + file.string() + " is of another sweep than " + files.front().string() + " (" +
                       why + ")");
    }
    const files::Folder dir = files::Folder::user(file.parent_path());
    for (const SummaryRow& r : s.rows) {
      if (r.run >= runs)
        throw InputError("--merge: " + file.string() + ": a row of run " + std::to_string(r.run) +
                         ", but the sweep has " + std::to_string(runs) + " run(s) (# runs: " + std::to_string(runs) +
                         ")");
      std::string why;
      if (run_complete(s.header, r.text, dir, why)) rows.emplace(r.run, std::pair{r.text, file.parent_path()});
    }
  }
  std::string missing;
  for (std::size_t k = 0; k < runs; ++k)
    if (!rows.count(k)) missing += (missing.empty() ? "" : ", ") + std::to_string(k);
  if (!missing.empty())
    throw InputError("--merge: run(s) " + missing + " of " + std::to_string(runs) +
                     " are missing or incomplete; finish their shards with --resume, then merge again");
  const std::size_t csv_column = column(csv_fields(header), "csv", files.front());
  for (const auto& [run, row_dir] : rows) {
    const auto& [row, dir] = row_dir;
    if (files::same_file(dir, out)) continue;
    const files::Folder from = files::Folder::user(dir);
    const std::string csv = csv_fields(row)[csv_column];
    const std::string stem = fs::path(csv).stem().string();
    for (const std::string& name : {csv, stem + ".summary.json", stem + ".budget.csv"})
      if (from.has(name)) files::Output::in(into, name).write_atomic(from.read(name));
  }
  CsvFile::Context ctx;
  for (const std::string& c : context) {
    const auto colon = c.find(": ");
    ctx.emplace_back(c.substr(2, colon - 2), colon == std::string::npos ? "" : c.substr(colon + 2));
  }
  CsvFile summary(files::Output::in(into, "summary.csv"), header, ctx);
  for (const auto& [run, row_dir] : rows) summary.row(row_dir.first);
  summary.close();
  log << "merge: " << rows.size() << " run(s) from " << files.size() << " summary file(s) -> "
      << (out / "summary.csv").string() << "\n";
  return rows.size();
}

}  // namespace softlab::lab
