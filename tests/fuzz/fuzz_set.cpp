// SPDX-License-Identifier: MIT
// Fuzz target: the --set language. Each line of the input is one KEY=VALUE (or a sweep's
// KEY=V1,V2,...), applied to the default scene before it is read: any bytes must give a scene,
// an InputError or a UsageError, never a crash, a hang or a sanitizer report (paths of any
// length and depth, arrays, cases, presets).
#include "core/errors.hpp"
#include "lab/sweep.hpp"
#include "solver/scene/builtin_scenes.hpp"
#include "solver/scene/scene.hpp"

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace softlab;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  static const std::string_view scene = try_named(builtin_scenes(), "default")->text;
  std::vector<Override> overrides;
  try {
    for (std::size_t start = 0; start < text.size();) {
      const std::size_t end = std::min(text.find('\n', start), text.size());
      const std::string_view line = text.substr(start, end - start);
      start = end + 1;
      const lab::SweepAxis axis = lab::parse_axis(line);  // the sweep's split, then each value alone
      for (const std::string& v : axis.values) overrides.push_back({axis.key, v});
    }
    (void)parse_scene(scene, "default.toml", mesh_dir(), overrides);
  } catch (const InputError&) {
  } catch (const UsageError&) {
  }
  return 0;
}
