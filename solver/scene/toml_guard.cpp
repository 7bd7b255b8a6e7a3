// SPDX-License-Identifier: MIT
#include "solver/scene/toml_guard.hpp"

#include "core/errors.hpp"
#include "core/limits.hpp"

#include <algorithm>
#include <cstring>
#include <string>
#include <vector>

namespace softlab::inline solver {

namespace {

// Skips the string that starts at text[i] (a quote) and returns the index after it; counts the
// newlines of a multi-line string into `line`. An unterminated string ends the scan (toml++
// reports it).
std::size_t skip_string(std::string_view text, std::size_t i, std::size_t& line) {
  const char q = text[i];
  const bool multi = text.substr(i, 3) == std::string_view(q == '"' ? "\"\"\"" : "'''");
  i += multi ? 3 : 1;
  while (i < text.size()) {
    const char c = text[i];
    if (c == '\\' && q == '"') {
      i += 2;
      continue;
    }
    if (c == '\n') {
      if (!multi) return i;  // toml++ will say the string is unterminated
      ++line;
    }
    if (c == q && (!multi || text.substr(i, 3) == std::string_view(q == '"' ? "\"\"\"" : "'''")))
      return i + (multi ? 3 : 1);
    ++i;
  }
  return std::min(i, text.size());  // an escape as the last byte steps past the end
}

}  // namespace

// long: one state machine over the text, each character's case beside the others
void check_toml_nesting(std::string_view text, std::string_view name, int limit) {
  const int max = limit > 0 ? limit : static_cast<int>(softlab::limit(LimitKind::key_depth));
  struct Level {
    bool table;  // an inline table (keys inside) or an array (values inside)
    int dots;    // the dotted components of the key being read at this level
  };
  std::vector<Level> open;  // the arrays and inline tables open here
  int header = 0;           // components of the last [table] header
  int dots = 0;             // components of the key being read at the top level
  int sum = 0;              // dots of every open level
  bool key = true;          // reading a key (else a value)
  std::size_t line = 1;
  const auto check = [&](std::size_t at_line) {
    const int depth = header + dots + sum + static_cast<int>(open.size());
    if (depth > max)
      throw InputError(std::string(name) + ":" + std::to_string(at_line) + ": tables, arrays and dotted keys nest " +
                       std::to_string(depth) + " deep here; at most " + std::to_string(max) + " (" +
                       limit_hint(LimitKind::key_depth) + ")");
  };
  // Only these bytes change the state; strcspn (vectorised in the C library) steps over the rest.
  // It stops at a NUL too, which the text may hold: a NUL is skipped as one ordinary byte.
  const std::string copy(text);
  constexpr const char* kSpecial = "\"'#\n[]{},.=";
  for (std::size_t i = 0; i < text.size(); ++i) {
    i += std::strcspn(copy.c_str() + i, kSpecial);
    if (i >= text.size()) break;
    const char c = text[i];
    if (c == '\0') continue;
    if (c == '"' || c == '\'') {
      i = skip_string(text, i, line) - 1;
      continue;
    }
    if (c == '#') {  // a comment, to the end of the line
      const void* end = std::memchr(copy.data() + i, '\n', text.size() - i);
      i = end ? static_cast<std::size_t>(static_cast<const char*>(end) - copy.data()) - 1 : text.size();
      continue;
    }
    if (c == '\n') {
      ++line;
      if (open.empty()) key = true, dots = 0;
      continue;
    }
    if (open.empty() && key && dots == 0 && c == '[') {  // a table header: [a.b] or [[a.b]]
      int components = 1 + (i + 1 < text.size() && text[i + 1] == '[' ? 1 : 0);
      header = 0;
      for (++i; i < text.size() && text[i] != '\n' && text[i] != ']'; ++i) {
        if (text[i] == '"' || text[i] == '\'')
          i = skip_string(text, i, line) - 1;
        else if (text[i] == '.')
          ++components;
        if (components > max) break;
        if (text[i] == '\n') break;
      }
      header = components;
      check(line);
      while (i < text.size() && text[i] == ']') ++i;
      --i;
      continue;
    }
    if (key) {
      if (c == '.') {
        ++(open.empty() ? dots : open.back().dots);
        if (!open.empty()) ++sum;
        check(line);
      } else if (c == '=') {
        key = false;
      } else if (c == '}' && !open.empty() && open.back().table) {  // an empty inline table
        sum -= open.back().dots;
        open.pop_back();
        key = false;
      }
      continue;
    }
    if (c == '[' || c == '{') {
      open.push_back({c == '{', 0});
      key = c == '{';
      check(line);
    } else if ((c == ']' || c == '}') && !open.empty()) {
      sum -= open.back().dots;
      open.pop_back();
    } else if (c == ',' && !open.empty()) {
      sum -= open.back().dots;
      open.back().dots = 0;
      key = open.back().table;
    }
  }
}

}  // namespace softlab::solver
