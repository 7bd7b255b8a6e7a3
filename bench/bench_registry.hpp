// SPDX-License-Identifier: MIT
// Benchmarks register through this list, run from main() once every static object exists
// (built-in scene tables, caches), instead of through static initialisers.
#pragma once

#include <functional>
#include <vector>

namespace softlab::bench {

inline std::vector<std::function<void()>>& registrations() {
  static std::vector<std::function<void()>> list;
  return list;
}

struct Registrar {
  explicit Registrar(std::function<void()> f) { registrations().push_back(std::move(f)); }
};

}  // namespace softlab::bench
