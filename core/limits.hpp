// SPDX-License-Identifier: MIT
// The sizes softlab checks before it allocates: what one command may read, build or write. Each
// has a name, so a message can say which was passed and how to raise it (`--limit NAME=N` on
// every command that computes; docs/reliability.md "Files and limits"). The defaults leave room for every built-in
// scene, study and benchmark many times over and stop a typo long before it exhausts memory.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>

namespace softlab {

struct Limit {
  std::string_view name;
  std::string_view doc;
  double value;
};

enum class LimitKind : std::size_t {
  input_bytes,  // any one file read: scene, mesh, points, frames, summaries
  points,       // a scene's points, every body and copy together
  bodies,       // a scene's bodies, copies included
  runs,         // a sweep's runs
  page_frames,  // frames packed into one viewer page (more are thinned)
  page_bytes,   // bytes of one viewer page's data (more frames are thinned)
  key_depth,    // nesting of a scene's tables, arrays and dotted keys
  count
};

// The table, in LimitKind order.
[[nodiscard]] std::span<const Limit> limits();
[[nodiscard]] double limit(LimitKind k);

// "points=1e8": sets one limit for this process; throws UsageError for an unknown name or a value
// that is not a positive number.
void set_limit(std::string_view assignment);

// "; --limit points=N raises it": the tail of every message about limit k.
[[nodiscard]] std::string limit_hint(LimitKind k);

// Throws InputError "<what>: <amount> is over the limit of <limit> <name> (--limit ...)" when
// amount > limit(k).
void check_limit(LimitKind k, double amount, std::string_view what);

}  // namespace softlab
