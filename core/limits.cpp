// SPDX-License-Identifier: MIT
#include "core/limits.hpp"

#include "core/errors.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>

namespace softlab {

namespace {

std::array<Limit, static_cast<std::size_t>(LimitKind::count)> g_limits{{
    {"input_bytes", "bytes of any one file read (scene, mesh, points, frames, summary)", 1073741824.0},
    {"points", "points of one scene, every body and copy together", 5e7},
    {"bodies", "bodies of one scene, lattice copies included", 1e5},
    {"runs", "runs of one sweep", 1e5},
    {"page_frames", "frames in one viewer page (more are thinned to fit)", 2e4},
    {"page_bytes", "bytes of one viewer page's data (more frames are thinned to fit)", 536870912.0},
    {"key_depth", "nesting of a scene's tables, arrays and dotted keys", 32},
}};

std::string shown(double v) {
  char buf[32];
  if (v == std::floor(v) && v < 1e15)
    std::snprintf(buf, sizeof buf, "%.0f", v);
  else
    std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

}  // namespace

std::span<const Limit> limits() { return g_limits; }

double limit(LimitKind k) { return g_limits[static_cast<std::size_t>(k)].value; }

void set_limit(std::string_view assignment) {
  const auto eq = assignment.find('=');
  const std::string_view name = assignment.substr(0, eq);
  for (Limit& l : g_limits) {
    if (l.name != name) continue;
    if (eq == std::string_view::npos) break;
    const std::string text(assignment.substr(eq + 1));
    double v = 0;
    const auto r = std::from_chars(text.data(), text.data() + text.size(), v);
    if (text.empty() || r.ec != std::errc() || r.ptr != text.data() + text.size() || !(v > 0) || !std::isfinite(v))
      throw UsageError("--limit " + std::string(assignment) + ": the value must be a positive number");
    l.value = v;
    return;
  }
  std::string names;
  for (const Limit& l : g_limits) names += (names.empty() ? "" : ", ") + std::string(l.name);
  throw UsageError("--limit " + std::string(assignment) + ": expected NAME=N with NAME one of " + names);
}

std::string limit_hint(LimitKind k) {
  return "--limit " + std::string(g_limits[static_cast<std::size_t>(k)].name) + "=N raises it";
}

void check_limit(LimitKind k, double amount, std::string_view what) {
  const Limit& l = g_limits[static_cast<std::size_t>(k)];
  if (!(amount <= l.value))
    throw InputError(std::string(what) + ": " + shown(amount) + " is over the limit of " + shown(l.value) + " " +
                     std::string(l.name) + " (" + limit_hint(k) + ")");
}

}  // namespace softlab
