// SPDX-License-Identifier: MIT
#include "core/format.hpp"

#include <cmath>
#include <cstdio>

namespace softlab {

std::string format_number(double v, int digits) {
  char buf[40];
  const int n = std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return std::string(buf, static_cast<std::size_t>(n));
}

std::string csv_number(double v, int digits) { return std::isfinite(v) ? format_number(v, digits) : std::string(); }

std::string csv_fixed(double v, int decimals) {
  if (!std::isfinite(v)) return {};
  char buf[48];
  const int n = std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return std::string(buf, static_cast<std::size_t>(n));
}

}  // namespace softlab
