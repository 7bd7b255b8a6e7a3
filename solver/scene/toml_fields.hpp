// SPDX-License-Identifier: MIT
// A TOML table read field by field (the scene reader's only access to toml++). Every key read
// is remembered, so finish() can refuse keys nobody asked for (a typo must not be silently
// ignored); every failure names the file, line and field: "FILE:LINE: body[0].spring.ks: ...".
#pragma once

#include "core/format.hpp"
#include "core/types.hpp"

#include <toml++/toml.h>

#include <array>
#include <set>
#include <span>
#include <string>
#include <string_view>

namespace softlab::inline solver {

class Fields {
 public:
  Fields(const toml::table& table, std::string path, std::string_view file)
      : table_(table), path_(std::move(path)), file_(file) {}

  [[noreturn]] void fail(const toml::node* node, std::string_view key, const std::string& what) const;
  [[nodiscard]] std::string field(std::string_view key) const;
  [[nodiscard]] std::string_view file() const { return file_; }
  [[nodiscard]] const toml::table& table() const { return table_; }

  const toml::node* get(std::string_view key);     // marks the key as read
  const toml::table* table(std::string_view key);  // a sub-table, or nullptr when absent

  // Typed reads of a present node (the caller got it with get()).
  double number(const toml::node* n, std::string_view key) const;
  int integer(const toml::node* n, std::string_view key) const;
  std::string string(const toml::node* n, std::string_view key) const;
  Vec3d vec3(const toml::node* n, std::string_view key) const;
  bool boolean(const toml::node* n, std::string_view key) const;
  std::size_t choice(const toml::node* n, std::string_view key, std::span<const Choice> choices) const;
  std::array<int, 3> counts(const toml::node* n, std::string_view key) const;

  void finish() const;  // refuses every key no one read

 private:
  const toml::table& table_;
  std::string path_;
  std::string_view file_;
  std::set<std::string> used_;
};

}  // namespace softlab::solver
