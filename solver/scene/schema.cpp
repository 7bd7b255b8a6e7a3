// SPDX-License-Identifier: MIT
// The public view of the schema (schema.hpp), built once from the declarations.
#include "solver/scene/schema.hpp"

#include "neighbors/neighbor_search.hpp"
#include "solver/forces/added_term.hpp"
#include "solver/integrators/table.hpp"
#include "solver/scene/schema_keys.hpp"

#include <vector>

namespace softlab::inline solver {

namespace {

std::string choice_names(std::span<const Choice> choices) { return joined_names(choices, " | "); }

// The names a table-checked key accepts.
std::string table_names(Check check) {
  switch (check) {
    case Check::integrator:
      return joined_names(integrators(), " | ");
    case Check::backend:
      return joined_names(neighbors::backends(), " | ");
    case Check::generator:
      return joined_names(generators(), " | ");
    case Check::force_term:
      return joined_names(added_terms(), " | ");
    default:
      return {};
  }
}

template <class T>
void add_section(std::vector<KeyInfo>& out, const schema::Section<T>& section, const T& defaults) {
  if (!section.path.empty())
    out.push_back({std::string(section.path), {}, KeyType::table, {}, Check::none, section.doc, {}, {}, {}});
  for (const schema::Decl<T>& d : section.keys) {
    KeyInfo k;
    k.path = section.path.empty() ? std::string(d.name) : std::string(section.path) + "." + std::string(d.name);
    k.short_name = d.short_name;
    k.type = d.type;
    k.unit = d.unit;
    k.check = d.check;
    k.doc = d.doc;
    k.choices = d.choices.empty() ? table_names(d.check) : choice_names(d.choices);
    k.applies_to = d.applies_to;
    k.default_text = d.show(defaults, d.choices);
    out.push_back(std::move(k));
  }
}

std::vector<KeyInfo> build_keys() {
  std::vector<KeyInfo> keys;
  const Scene scene;
  const BodySpec body;
  add_section(keys, schema::kTop, scene);
  add_section(keys, schema::kSimulation, scene);
  add_section(keys, schema::kBody, body);
  add_section(keys, schema::kMesh, body.mesh);
  add_section(keys, schema::kWeights, body.weights);
  add_section(keys, schema::kSpring, body);
  add_section(keys, schema::kSph, body);
  add_section(keys, schema::kPressure, body);
  add_section(keys, schema::kBreathing, body.breathing);
  add_section(keys, schema::kLung, body.lung);
  add_section(keys, schema::kCollider, ColliderSpec{});
  return keys;
}

}  // namespace

std::span<const ExclusiveKeys> exclusive_keys() {
  static constexpr std::array<ExclusiveKeys, 1> kExclusive{{{"body.sph.k", "body.sph.strength", "the gas constant"}}};
  return kExclusive;
}

std::span<const KeyInfo> scene_keys() {
  static const std::vector<KeyInfo> keys = build_keys();
  return keys;
}

const KeyInfo* try_scene_key(std::string_view path) {
  for (const KeyInfo& k : scene_keys())
    if (k.path == path) return &k;
  return nullptr;
}

std::string key_comment(const KeyInfo& k) {
  std::string c(k.doc);
  if (!k.unit.empty()) c += ", " + std::string(k.unit);
  // A choice's values are the schema's; names from a table (integrators, backends, generators)
  // grow with it, so the comment points to the listing instead of copying it.
  if (k.type == KeyType::choice)
    c += ": " + k.choices;
  else if (!k.choices.empty())
    c += " (softlab list)";
  return c;
}

std::string expand_short_key(std::string_view key) {
  for (const KeyInfo& k : scene_keys())
    if (!k.short_name.empty() && k.short_name == key) return k.path;
  return std::string(key);
}

std::string short_key_names() {
  std::string out;
  for (const KeyInfo& k : scene_keys())
    if (!k.short_name.empty()) {
      if (!out.empty()) out += ' ';
      out += k.short_name;
    }
  return out;
}

std::string_view type_name(KeyType t) {
  switch (t) {
    case KeyType::table:
      return "table";
    case KeyType::number:
      return "number";
    case KeyType::integer:
      return "integer";
    case KeyType::text:
      return "string";
    case KeyType::choice:
      return "choice";
    case KeyType::vec3:
      return "[x, y, z]";
    case KeyType::boolean:
      return "boolean";
    case KeyType::counts:
      return "[nx, ny, nz]";
  }
  return "?";
}

std::span<const Choice> collider_types() { return schema::kColliderTypes; }

}  // namespace softlab::solver
