// A CSV file for the lab's results: `# key: value` context lines, a header, then rows flushed
// one by one so an interrupted study keeps everything it measured.
#pragma once

#include "solver/types.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace softlab::lab {

class CsvFile {
 public:
  CsvFile(const std::filesystem::path& path, std::string_view study, std::string_view header,
          const std::vector<std::pair<std::string, std::string>>& context = {})
      : path_(path) {
    if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
    file_ = std::fopen(path.string().c_str(), "w");
    if (!file_) throw InputError(path.string() + ": cannot be opened for writing");
    std::fprintf(file_, "# study: %s\n", std::string(study).c_str());
    for (const auto& [k, v] : context) std::fprintf(file_, "# %s: %s\n", k.c_str(), v.c_str());
    std::fprintf(file_, "%s\n", std::string(header).c_str());
  }
  CsvFile(const CsvFile&) = delete;
  CsvFile& operator=(const CsvFile&) = delete;
  ~CsvFile() {
    if (file_) std::fclose(file_);
  }

  // One row, already formatted (fields joined by commas).
  void row(const std::string& line) {
    std::fprintf(file_, "%s\n", line.c_str());
    if (std::fflush(file_) != 0 || std::ferror(file_))
      throw InputError(path_.string() + ": write failed (disk full?)");
  }
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
  std::FILE* file_ = nullptr;
};

// Formats a number for a CSV field: %.6g, or empty when it is not finite (never "nan").
inline std::string num(double v) {
  if (!std::isfinite(v)) return "";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

// A CSV field in double quotes, inner quotes doubled.
inline std::string csv_quoted(std::string_view s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += (c == '\n' ? ' ' : c);
  }
  return out + "\"";
}

template <class... T>
std::string join(const T&... fields) {
  std::string out;
  bool first = true;
  ((out += (first ? "" : ","), out += fields, first = false), ...);
  return out;
}

}  // namespace softlab::lab
