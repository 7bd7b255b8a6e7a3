// SPDX-License-Identifier: MIT
// A suite over a table's entries: their names as GoogleTest parameters, read when the tests start
// (the table as it is then, with what the program registered), and each test named by its entry.
#pragma once

#include <gtest/gtest.h>

#include <string>
#include <string_view>
#include <vector>

namespace softlab::harness {

template <class Table>
[[nodiscard]] std::vector<std::string_view> entry_names(const Table& table) {
  std::vector<std::string_view> names;
  for (const auto& entry : table) names.push_back(entry.name);
  return names;
}

inline std::string entry_param_name(const ::testing::TestParamInfo<std::string_view>& p) {
  return std::string(p.param);
}

}  // namespace softlab::harness
