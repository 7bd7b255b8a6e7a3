// SPDX-License-Identifier: MIT
// Scenes from text, files or the built-in set; the reading itself is scene_reader.cpp's.
#include "solver/scene/scene.hpp"

#include "core/files.hpp"
#include "solver/mesh/mesh_io.hpp"
#include "solver/scene/builtin_scenes.hpp"
#include "solver/scene/scene_reader.hpp"
#include "solver/scene/toml_guard.hpp"

namespace softlab::inline solver {

namespace {

struct SceneText {
  std::string text, name;
  std::filesystem::path base_dir, source;
};

SceneText scene_text(std::string_view file_or_builtin) {
  if (const BuiltinScene* b = try_named(builtin_scenes(), file_or_builtin))
    return {std::string(b->text), "<built-in " + std::string(b->name) + ">", mesh_dir(), {}};
  const std::filesystem::path path(file_or_builtin);
  std::error_code ec;
  if (!std::filesystem::exists(std::filesystem::symlink_status(path, ec)) || ec)
    throw InputError(std::string(file_or_builtin) +
                     ": no such scene file or built-in scene (built-in: " + joined_names(builtin_scenes()) + ")");
  return {files::read_file(path), path.string(), path.parent_path(), path};
}

}  // namespace

Scene parse_scene(std::string_view toml_text, std::string_view name, const std::filesystem::path& base_dir,
                  std::span<const Override> overrides) {
  toml::table root;
  check_toml_nesting(toml_text, name);  // before toml++, which recurses as deep as the text nests
  try {
    root = toml::parse(toml_text, name);
  } catch (const toml::parse_error& e) {
    throw InputError(std::string(name) + ":" + std::to_string(e.source().begin.line) + ": " +
                     std::string(e.description()));
  }
  for (const Override& o : overrides) apply_override(root, o, name);
  if (overrides.empty()) return read_scene(root, name, base_dir);
  try {
    return read_scene(root, name, base_dir);
  } catch (const InputError& e) {  // say which changes the refused value may come from
    std::string list;
    for (const Override& o : overrides) list += (list.empty() ? "" : " ") + o.key + "=" + o.value;
    throw InputError(std::string(e.what()) + " (with " + list + ")");
  }
}

Scene load_scene(std::string_view file_or_builtin, std::span<const Override> overrides) {
  const SceneText t = scene_text(file_or_builtin);
  Scene s = parse_scene(t.text, t.name, t.base_dir, overrides);
  s.source = t.source;
  return s;
}

std::vector<std::string> scene_cases(std::string_view file_or_builtin) {
  const SceneText t = scene_text(file_or_builtin);
  std::vector<std::string> names;
  check_toml_nesting(t.text, t.name);
  try {
    const toml::table root = toml::parse(t.text, t.name);
    if (const toml::table* cases = root.get_as<toml::table>("case"))
      for (auto&& [k, v] : *cases) names.emplace_back(k.str());
  } catch (const toml::parse_error&) {
    (void)load_scene(file_or_builtin);  // reports the parse error with its line
  }
  return names;
}

}  // namespace softlab::solver
