// The --set language: KEY=VALUE applied to a scene's TOML before it is read (so a bad value gets
// the message a file would), short names from the schema, cases and presets.
#include "solver/scene/scene_reader.hpp"
#include "solver/scene/schema.hpp"

#include <array>
#include <sstream>

namespace softlab {

namespace {

constexpr std::array kPresets{
    Preset{"teschner_solids", "3.3.1", "A versatile and robust model for geometrically complex deformable solids", "default", {1, 0, 1, 1}},
    Preset{"eberhardt_cloth", "3.3.2", "A fast, flexible, particle-system model for cloth draping", "cloth", {1, 0, 0, 1}},
    Preset{"bhat_video_cloth", "3.3.3", "Estimating cloth simulation parameters from video", "cloth", {1, 0, 0, 1}},
    Preset{"underwater_cloth", "3.3.4", "Underwater cloth simulation with fractional derivatives", "cloth", {1, 1, 0, 1}},
    Preset{"position_based", "3.3.5", "Position based dynamics", "default", {1, 0, 1, 1}},
    Preset{"soft_characters", "3.3.6", "Soft articulated characters with fast contact handling", "default", {1, 0, 1, 1}},
    Preset{"primo", "3.3.7", "PriMo: coupled prisms for intuitive surface modeling", "default", {1, 0, 1, 1}},
};

// Keys that say the same thing two ways: setting one drops the other from its table, so a scene
// file that gives the gas constant as a strength can still be swept over k, and the other way.
constexpr std::array<std::array<std::string_view, 2>, 1> kExclusive{{{"body.sph.k", "body.sph.strength"}}};

void drop_exclusive(toml::table& t, const std::string& full) {
  for (const auto& pair : kExclusive)
    for (int side = 0; side < 2; ++side)
      if (full == pair[side]) {
        const std::string_view other = pair[1 - side];
        t.erase(std::string(other.substr(other.rfind('.') + 1)));
      }
}

// The TOML value of an override's text: integer, float, boolean, else string.
void set_value(toml::table& t, const std::string& key, const std::string& text) {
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

// `path` relative to table t; `full` is the whole dotted path (to find its declaration).
void set_path(toml::table& t, std::string_view path, const std::string& text, const std::string& full,
              const std::string& key_given) {
  const auto dot = path.find('.');
  const std::string head(path.substr(0, dot));
  if (head.empty()) throw InputError("--set " + key_given + ": empty key");
  if (dot == std::string_view::npos) {
    drop_exclusive(t, full);
    return set_value(t, head, text);
  }
  const std::string_view rest = path.substr(dot + 1);
  toml::node* n = t.get(head);
  if (n && n->is_array()) {  // [[body]] or [[collider]]: every entry the key applies to
    const KeyInfo* key = find_scene_key(full);
    for (auto& e : *n->as_array()) {
      toml::table* et = e.as_table();
      if (!et) continue;
      if (key && !key->applies_to.empty() &&
          (!et->get("type") || et->get("type")->value_or(std::string()) != key->applies_to))
        continue;
      set_path(*et, rest, text, full, key_given);
    }
    return;
  }
  if (!n) n = t.insert_or_assign(head, toml::table{}).first->second.as_table();
  if (!n->is_table()) throw InputError("--set " + key_given + ": '" + head + "' is not a table in this scene");
  set_path(*n->as_table(), rest, text, full, key_given);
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
  const Preset* p = find_named(kPresets, o.value);
  if (!p) throw InputError("--set preset=" + o.value + ": unknown preset (expected one of: " + joined_names(kPresets) + ")");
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
  throw InputError("a case's values must be numbers, booleans or strings");
}

void apply_override(toml::table& root, const Override& o, std::string_view scene_name, int depth) {
  if (o.key == "case") return apply_case(root, o, scene_name, depth);
  if (o.key == "preset") return apply_preset(root, o, scene_name, depth);
  const std::string path = expand_short_key(o.key);
  set_path(root, path, o.value, path, o.key);
}

Override parse_override(std::string_view a) {
  const auto eq = a.find('=');
  if (eq == std::string_view::npos || eq == 0)
    throw InputError("--set '" + std::string(a) + "': expected KEY=VALUE");
  return {std::string(a.substr(0, eq)), std::string(a.substr(eq + 1))};
}

std::span<const Preset> presets() { return kPresets; }

}  // namespace softlab
