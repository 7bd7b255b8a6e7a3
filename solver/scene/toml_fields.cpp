// SPDX-License-Identifier: MIT
#include "solver/scene/toml_fields.hpp"

#include <cmath>
#include <sstream>

namespace softlab::inline solver {

void Fields::fail(const toml::node* node, std::string_view key, const std::string& what) const {
  std::string where(file_);
  const auto& src = node ? node->source() : table_.source();
  if (src.begin.line > 0) where += ":" + std::to_string(src.begin.line);
  throw InputError(where + ": " + field(key) + ": " + what);
}

std::string Fields::field(std::string_view key) const {
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

const toml::node* Fields::get(std::string_view key) {
  used_.insert(std::string(key));
  return table_.get(key);
}

const toml::table* Fields::table(std::string_view key) {
  const toml::node* n = get(key);
  if (!n) return nullptr;
  if (!n->is_table()) fail(n, key, "must be a table");
  return n->as_table();
}

double Fields::number(const toml::node* n, std::string_view key) const {
  if (!n->is_number()) fail(n, key, "must be a number");
  const double v = *n->value<double>();
  if (!std::isfinite(v)) fail(n, key, "must be finite (got " + format_number(v) + ")");
  return v;
}

int Fields::integer(const toml::node* n, std::string_view key) const {
  if (!n->is_integer()) fail(n, key, "must be an integer");
  const std::int64_t v = *n->value<std::int64_t>();
  if (v < -1000000000LL || v > 1000000000LL) fail(n, key, "integer out of range");
  return static_cast<int>(v);
}

std::string Fields::string(const toml::node* n, std::string_view key) const {
  if (!n->is_string()) fail(n, key, "must be a string");
  return *n->value<std::string>();
}

Vec3d Fields::vec3(const toml::node* n, std::string_view key) const {
  const toml::array* a = n->as_array();
  if (!a || a->size() != 3) fail(n, key, "must be an array of 3 numbers");
  Vec3d v;
  for (int c = 0; c < 3; ++c) {
    const toml::node* e = a->get(static_cast<std::size_t>(c));
    if (!e->is_number()) fail(n, key, "must be an array of 3 numbers");
    v[c] = *e->value<double>();
    if (!std::isfinite(v[c])) fail(n, key, "component " + std::to_string(c) + " is not finite");
  }
  return v;
}

bool Fields::boolean(const toml::node* n, std::string_view key) const {
  if (!n->is_boolean()) fail(n, key, "must be true or false");
  return *n->value<bool>();
}

std::size_t Fields::choice(const toml::node* n, std::string_view key, std::span<const Choice> choices) const {
  const std::string s = string(n, key);
  for (std::size_t k = 0; k < choices.size(); ++k)
    if (choices[k].name == s) return k;
  fail(n, key, "unknown value '" + s + "' (expected one of: " + joined_names(choices) + ")");
}

std::array<int, 3> Fields::counts(const toml::node* n, std::string_view key) const {
  const toml::array* a = n->as_array();
  if (!a || a->size() != 3) fail(n, key, "must be an array of 3 integers");
  std::array<int, 3> out{};
  for (std::size_t c = 0; c < 3; ++c) {
    const toml::node* e = a->get(c);
    if (!e->is_integer() || *e->value<std::int64_t>() < 1 || *e->value<std::int64_t>() > 1000)
      fail(n, key, "must be 3 integers in 1..1000");
    out[c] = static_cast<int>(*e->value<std::int64_t>());
  }
  return out;
}

void Fields::finish() const {
  for (auto&& [k, v] : table_)
    if (!used_.contains(std::string(k.str())))
      fail(&v, k.str(), "unknown key (check the spelling; softlab list --keys shows every key)");
}

}  // namespace softlab::solver
