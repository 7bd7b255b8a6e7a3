// The one CSV writer (a run's frames, a sweep's summary, the lab's studies): `# key: value`
// context lines, a header, then rows flushed one by one so an interrupted run or study keeps
// everything it measured. A file that cannot be written is an IoError naming it.
#pragma once

#include "solver/types.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace softlab {

class CsvFile {
 public:
  using Context = std::vector<std::pair<std::string, std::string>>;

  CsvFile(const std::filesystem::path& path, std::string_view header, const Context& context = {})
      : path_(path) {
    std::error_code ec;
    if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path(), ec);
    file_ = ec ? nullptr : std::fopen(path.string().c_str(), "w");
    if (!file_) throw IoError(path.string() + ": cannot be opened for writing");
    for (const auto& [k, v] : context) std::fprintf(file_, "# %s: %s\n", k.c_str(), v.c_str());
    std::fprintf(file_, "%s\n", std::string(header).c_str());
    flush();
  }
  CsvFile(const CsvFile&) = delete;
  CsvFile& operator=(const CsvFile&) = delete;
  ~CsvFile() {
    if (file_) std::fclose(file_);
  }

  // One row, already formatted (fields joined by commas).
  void row(std::string_view line) {
    std::fwrite(line.data(), 1, line.size(), file_);
    std::fputc('\n', file_);
    flush();
  }
  // Closes the file; an error that only shows now (a full disk) is an IoError too.
  void close() {
    if (!file_) return;
    const bool failed = std::fflush(file_) != 0 || std::ferror(file_) != 0;
    const bool close_failed = std::fclose(file_) != 0;
    file_ = nullptr;
    if (failed || close_failed) throw IoError(path_.string() + ": write failed (disk full?)");
  }
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }

 private:
  void flush() {
    if (std::fflush(file_) != 0 || std::ferror(file_))
      throw IoError(path_.string() + ": write failed (disk full?)");
  }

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

}  // namespace softlab
