// SPDX-License-Identifier: MIT
#include "core/data_dir.hpp"

#include <cstdlib>
#include <system_error>

#ifndef SOFTLAB_SOURCE_MESH_DIR
#define SOFTLAB_SOURCE_MESH_DIR "data/meshes"
#endif
#ifndef SOFTLAB_SOURCE_VIEW_DIR
#define SOFTLAB_SOURCE_VIEW_DIR "tools/view"
#endif

namespace softlab {

namespace fs = std::filesystem;

namespace {

fs::path& fallback() {
  static fs::path dir;
  return dir;
}

fs::path from_env(const char* name) {
  const char* value = std::getenv(name);
  return value && *value ? fs::path(value) : fs::path();
}

}  // namespace

fs::path installed_data_dir() {
  if (fs::path env = from_env("SOFTLAB_DATA_DIR"); !env.empty()) return env;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);  // the file itself, wherever it was moved
  if (!ec && exe.has_parent_path()) {
    fs::path share = exe.parent_path().parent_path() / "share" / "softlab";
    if (fs::is_directory(share / "meshes", ec)) return share;
  }
  return fallback();
}

void set_fallback_data_dir(fs::path dir) { fallback() = std::move(dir); }

namespace {

// One part of the data: its own variable, else the installed folder's `part`, else the source's.
fs::path data_part(const char* env_name, const char* part, const char* source) {
  if (fs::path env = from_env(env_name); !env.empty()) return env;
  const fs::path installed = installed_data_dir();
  return installed.empty() ? fs::path(source) : installed / part;
}

}  // namespace

fs::path mesh_dir() { return data_part("SOFTLAB_MESH_DIR", "meshes", SOFTLAB_SOURCE_MESH_DIR); }

fs::path view_dir() { return data_part("SOFTLAB_VIEW_DIR", "view", SOFTLAB_SOURCE_VIEW_DIR); }

}  // namespace softlab
