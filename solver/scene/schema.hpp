// SPDX-License-Identifier: MIT
// The scene schema as data: one declaration per key (path, --set name, type, unit, check,
// default, doc) in solver/scene/schema.cpp drives the scene reader, the `--set` short names,
// the help text, `softlab list --keys`, and the comments of data/scenes/default.toml (a test
// checks they agree). Adding a scene key is its line there and the field it sets.
#pragma once

#include <span>
#include <string>
#include <string_view>

namespace softlab::inline solver {

enum class KeyType { table, number, integer, text, choice, vec3, boolean, counts };

// The check a value must pass, given or default; names from a table are checked against it.
enum class Check {
  none,
  positive,
  non_negative,
  unit_interval,
  at_least_one,
  integrator,
  backend,
  generator,
  force_term
};

struct KeyInfo {
  std::string path;             // "body.spring.ks"; a table: "body.spring"
  std::string_view short_name;  // its --set name ("ks"), or empty
  KeyType type = KeyType::number;
  std::string_view unit;  // SI unit, or empty
  Check check = Check::none;
  std::string_view doc;
  std::string choices;          // a choice's values, or the names a Check reads: "axial | isotropic"
  std::string_view applies_to;  // collider keys: the collider type that reads them; else empty
  std::string default_text;     // as TOML text; empty: no default (optional or required)
};

// Every table and key, in the order the reader reads them.
[[nodiscard]] std::span<const KeyInfo> scene_keys();
// The key at `path` ("body.mesh.generator"), or nullptr.
[[nodiscard]] const KeyInfo* try_scene_key(std::string_view path);

// Keys that say one thing two ways (the gas constant k, or the fluid strength that sets it): a
// scene gives one or the other, never both (the reader refuses both, naming the pair), and a
// --set of one drops the other, so a scene written with a strength can still be swept over k.
struct ExclusiveKeys {
  std::string_view first, second;  // full paths, in one table
  std::string_view why;            // what they both set
};
[[nodiscard]] std::span<const ExclusiveKeys> exclusive_keys();

// The comment a key carries in default.toml: "doc, unit: choices".
[[nodiscard]] std::string key_comment(const KeyInfo& key);

// "ks" → "body.spring.ks"; any other text is returned as it is.
[[nodiscard]] std::string expand_short_key(std::string_view key);
// "alpha beta ... collider_mode": every --set short name, for help texts.
[[nodiscard]] std::string short_key_names();

[[nodiscard]] std::string_view type_name(KeyType t);

}  // namespace softlab::solver
