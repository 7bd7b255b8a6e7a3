// SPDX-License-Identifier: MIT
// The one CSV writer (a run's frames, a sweep's summary, the lab's studies): `# key: value`
// context lines, a header, then rows written one by one (each one write(2), no buffer to lose)
// so an interrupted run or study keeps everything it measured. The file is opened through
// core/files.hpp; a file that cannot be written is an IoError naming it.
#pragma once

#include "core/files.hpp"
#include "core/format.hpp"
#include "core/types.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace softlab::inline run {

class CsvFile {
 public:
  using Context = std::vector<std::pair<std::string, std::string>>;

  CsvFile(const files::Output& file, std::string_view header, const Context& context = {}) : stream_(file.open()) {
    std::string head;
    for (const auto& [k, v] : context)
      head.append("# ").append(one_line(k)).append(": ").append(one_line(v)).append("\n");
    head.append(header).append("\n");
    stream_.write(head);
  }

  // One row, already formatted (fields joined by commas), written at once.
  void row(std::string_view line) {
    std::string text(line);
    text += '\n';
    stream_.write(text);
  }
  // Closes the file; an error that only shows now is an IoError too.
  void close() { stream_.close(); }
  [[nodiscard]] const std::filesystem::path& path() const { return stream_.path(); }

 private:
  static std::string one_line(std::string s) {  // a context value never starts a line of its own
    for (char& c : s)
      if (c == '\n' || c == '\r') c = ' ';
    return s;
  }
  files::Stream stream_;
};

// A number for a CSV field: %.6g, or empty when it is not finite (never "nan"; core/format.hpp).
inline std::string num(double v) { return csv_number(v, 6); }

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

}  // namespace softlab::run
