// SPDX-License-Identifier: MIT
// The scene reader's entry points inside solver/scene (scene.hpp is the public interface).
#pragma once

#include "solver/scene/scene.hpp"
#include "solver/scene/toml_fields.hpp"

#include <filesystem>
#include <string>
#include <string_view>

namespace softlab::inline solver {

// Validates a parsed scene against the schema; throws InputError "FILE:LINE: field: problem".
[[nodiscard]] Scene read_scene(const toml::table& root, std::string_view name, const std::filesystem::path& base_dir);

// A mesh file named in a scene: beside the scene file, else in the repository's mesh folder.
[[nodiscard]] std::filesystem::path resolve_mesh_file(const Fields& f, const toml::node* node,
                                                      const std::string& mesh_file,
                                                      const std::filesystem::path& base_dir);

// Applies one --set (or a case's or a preset's assignments) to the TOML before it is read.
void apply_override(toml::table& root, const Override& o, std::string_view scene_name, int depth = 0);

// The text of a TOML scalar, as --set would take it.
[[nodiscard]] std::string node_text(const toml::node& n);

}  // namespace softlab::solver
