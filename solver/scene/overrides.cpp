// SPDX-License-Identifier: MIT
// The --set language: KEY=VALUE applied to a scene's TOML before it is read (so a bad value gets
// the message a file would), short names from the schema, cases and presets.
#include "core/limits.hpp"
#include "solver/scene/scene_reader.hpp"
#include "solver/scene/schema.hpp"
#include "solver/scene/toml_guard.hpp"

#include <array>
#include <sstream>

namespace softlab::inline solver {

namespace {

constexpr std::array kPresets{
    Preset{"teschner_solids",
           "3.3.1",
           "A versatile and robust model for geometrically complex deformable solids",
           "default",
           {1, 0, 1, 1}},
    Preset{
        "eberhardt_cloth", "3.3.2", "A fast, flexible, particle-system model for cloth draping", "cloth", {1, 0, 0, 1}},
    Preset{"bhat_video_cloth", "3.3.3", "Estimating cloth simulation parameters from video", "cloth", {1, 0, 0, 1}},
    Preset{
        "underwater_cloth", "3.3.4", "Underwater cloth simulation with fractional derivatives", "cloth", {1, 1, 0, 1}},
    Preset{"position_based", "3.3.5", "Position based dynamics", "default", {1, 0, 1, 1}},
    Preset{
        "soft_characters", "3.3.6", "Soft articulated characters with fast contact handling", "default", {1, 0, 1, 1}},
    Preset{"primo", "3.3.7", "PriMo: coupled prisms for intuitive surface modeling", "default", {1, 0, 1, 1}},
};

// Setting one of two keys that say one thing (schema.hpp, exclusive_keys) drops the other.
void drop_exclusive(toml::table& t, const std::string& full) {
  for (const ExclusiveKeys& pair : exclusive_keys())
    for (const auto& [mine, other] : {std::pair{pair.first, pair.second}, std::pair{pair.second, pair.first}})
      if (full == mine) t.erase(std::string(other.substr(other.rfind('.') + 1)));
}

// The TOML value of an override's text: an array ("[0, -5, 0]"), integer, float, boolean, else
// string.
void set_value(toml::table& t, const std::string& key, const std::string& text, const std::string& key_given) {
  if (!text.empty() && text.front() == '[') {
    const std::string doc = "v = " + text;
    check_toml_nesting(doc, "--set " + key_given);
    try {
      toml::table parsed = toml::parse(doc, "--set " + key_given);
      if (toml::array* a = parsed.get_as<toml::array>("v"))
        t.insert_or_assign(key, std::move(*a));
      else
        throw UsageError("--set " + key_given + "=" + text + ": not an array");
    } catch (const toml::parse_error& e) {
      throw UsageError("--set " + key_given + "=" + text + ": not a TOML array (" + std::string(e.description()) + ")");
    }
    return;
  }
  if (text == "true" || text == "false") {
    t.insert_or_assign(key, text == "true");
    return;
  }
  char* end = nullptr;
  const long long i = std::strtoll(text.c_str(), &end, 10);
  if (!text.empty() && end && *end == '\0') {
    t.insert_or_assign(key, static_cast<std::int64_t>(i));
    return;
  }
  const double d = std::strtod(text.c_str(), &end);
  if (!text.empty() && end && *end == '\0') {
    t.insert_or_assign(key, d);
    return;
  }
  t.insert_or_assign(key, text);
}

// `path` (dotted) below the root table; every table it passes is made when missing, and an array
// of tables ([[body]], [[collider]]) takes the rest of the path in each entry the key applies to.
// A loop over a work list, not a recursion: a --set path's length is the user's.
void set_path(toml::table& root, const std::string& path, const std::string& text, const std::string& key_given) {
  std::vector<std::string> parts;
  for (std::size_t start = 0;;) {
    const auto dot = path.find('.', start);
    parts.emplace_back(path.substr(start, dot - start));
    if (parts.back().empty()) throw UsageError("--set " + key_given + ": empty key");
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  const int max = static_cast<int>(limit(LimitKind::key_depth));
  if (static_cast<int>(parts.size()) > max)
    throw UsageError("--set " + key_given.substr(0, 80) + (key_given.size() > 80 ? "..." : "") + ": a key of " +
                     std::to_string(parts.size()) + " components; at most " + std::to_string(max) + " (" +
                     limit_hint(LimitKind::key_depth) + ")");
  const KeyInfo* key = try_scene_key(path);
  std::vector<std::pair<toml::table*, std::size_t>> work{{&root, 0}};  // a table and the part it takes next
  while (!work.empty()) {
    auto [t, k] = work.back();
    work.pop_back();
    const std::string& head = parts[k];
    if (k + 1 == parts.size()) {
      drop_exclusive(*t, path);
      set_value(*t, head, text, key_given);
      continue;
    }
    toml::node* n = t->get(head);
    if (n && n->is_array()) {  // [[body]] or [[collider]]: every entry the key applies to
      for (auto& e : *n->as_array()) {
        toml::table* et = e.as_table();
        if (!et) continue;
        if (key && !key->applies_to.empty() &&
            (!et->get("type") || et->get("type")->value_or(std::string()) != key->applies_to))
          continue;
        work.emplace_back(et, k + 1);
      }
      continue;
    }
    if (!n) n = t->insert_or_assign(head, toml::table{}).first->second.as_table();
    if (!n->is_table()) throw InputError("--set " + key_given + ": '" + head + "' is not a table in this scene");
    work.emplace_back(n->as_table(), k + 1);
  }
}

void apply_case(toml::table& root, const Override& o, std::string_view scene_name, int depth) {
  const toml::table* cases = root.get_as<toml::table>("case");
  const toml::table* c = cases ? cases->get_as<toml::table>(o.value) : nullptr;
  if (!c) {
    std::string names;
    if (cases)
      for (auto&& [k, v] : *cases) names += (names.empty() ? "" : ", ") + std::string(k.str());
    throw InputError(std::string(scene_name) + ": no [case." + o.value + "] in this scene" +
                     (names.empty() ? std::string(" (it has no cases)") : " (cases: " + names + ")"));
  }
  if (depth > 0) throw InputError(std::string(scene_name) + ": [case." + o.value + "] may not name another case");
  const toml::table copy = *c;
  for (auto&& [k, v] : copy) {
    try {
      apply_override(root, {std::string(k.str()), node_text(v)}, scene_name, depth + 1);
    } catch (const InputError& e) {
      throw InputError(std::string(scene_name) + ": [case." + o.value + "]: " + e.what());
    }
  }
}

void apply_preset(toml::table& root, const Override& o, std::string_view scene_name, int depth) {
  const Preset* p = try_named(kPresets, o.value);
  if (!p)
    throw InputError("--set preset=" + o.value + ": unknown preset (expected one of: " + joined_names(kPresets) + ")");
  const auto num = [](double v) { return node_text(toml::value<double>(v)); };
  apply_override(root, {"alpha", num(p->weights.alpha)}, scene_name, depth + 1);
  apply_override(root, {"beta", num(p->weights.beta)}, scene_name, depth + 1);
  apply_override(root, {"gamma", num(p->weights.gamma)}, scene_name, depth + 1);
  apply_override(root, {"delta", num(p->weights.delta)}, scene_name, depth + 1);
}

}  // namespace

std::string node_text(const toml::node& n) {
  if (n.is_string()) return *n.value<std::string>();
  if (n.is_boolean()) return *n.value<bool>() ? "true" : "false";
  if (n.is_integer()) return std::to_string(*n.value<std::int64_t>());
  if (n.is_floating_point()) {
    std::ostringstream s;
    s.precision(17);
    s << *n.value<double>();
    return s.str();
  }
  if (const toml::array* a = n.as_array()) {  // as --set takes it: "[0, -5, 0]"
    std::string out = "[";
    for (std::size_t k = 0; k < a->size(); ++k) out += (k ? ", " : "") + node_text(*a->get(k));
    return out + "]";
  }
  throw InputError("a case's values must be numbers, booleans, strings or arrays of them");
}

void apply_override(toml::table& root, const Override& o, std::string_view scene_name, int depth) {
  if (o.key == "case") return apply_case(root, o, scene_name, depth);
  if (o.key == "preset") return apply_preset(root, o, scene_name, depth);
  set_path(root, expand_short_key(o.key), o.value, o.key);
}

Override parse_override(std::string_view a) {
  const auto eq = a.find('=');
  if (eq == std::string_view::npos || eq == 0) throw UsageError("--set '" + std::string(a) + "': expected KEY=VALUE");
  return {std::string(a.substr(0, eq)), std::string(a.substr(eq + 1))};
}

std::span<const Preset> presets() { return kPresets; }

}  // namespace softlab::solver
