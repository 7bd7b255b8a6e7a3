// SPDX-License-Identifier: MIT
// Series linked into one program only (the Bullet peer series) register through this list, run
// by run_benchmarks (suites.hpp) once every static object exists, not by static initialisers.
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
