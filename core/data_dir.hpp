// SPDX-License-Identifier: MIT
// Where softlab's data lives: the meshes the built-in scenes name and the viewer's files. An
// installed softlab keeps them in PREFIX/share/softlab, found from the executable's own path, so
// a moved prefix still works; a build tree uses the source tree it was built from.
#pragma once

#include <filesystem>

namespace softlab {

// The installed data folder: $SOFTLAB_DATA_DIR when set, else share/softlab beside the running
// executable's bin/ when that holds meshes, else the folder set_fallback_data_dir named; empty
// when none (a build tree).
[[nodiscard]] std::filesystem::path installed_data_dir();

// The data folder of the installed softlab a program was built against, for a program that does
// not live in that prefix: a project's own lab (softlab_add_lab) names it first thing in main.
void set_fallback_data_dir(std::filesystem::path dir);

// The meshes: $SOFTLAB_MESH_DIR, else installed_data_dir()/meshes, else the source tree's data/meshes.
[[nodiscard]] std::filesystem::path mesh_dir();

// The viewer's page and libraries: $SOFTLAB_VIEW_DIR, else installed_data_dir()/view, else the
// source tree's tools/view.
[[nodiscard]] std::filesystem::path view_dir();

}  // namespace softlab
