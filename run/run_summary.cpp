// SPDX-License-Identifier: MIT
#include "run/run_summary.hpp"

#include "run/build_info.hpp"

#include <nlohmann/json.hpp>

#include <cstdio>

namespace softlab::inline run {

void write_run_summary(const files::Output& file, const Scene& scene, const RunResult& r, std::string_view status) {
  char hash[32];
  std::snprintf(hash, sizeof hash, "%016llx", static_cast<unsigned long long>(r.state_hash));
  nlohmann::ordered_json j;
  j["scene"] = scene.name;
  j["status"] = status;
  j["frames_done"] = r.frames_done;
  j["frames_requested"] = r.frames_requested;
  j["interrupted_by_signal"] = r.interrupted_by;
  j["wall_seconds"] = r.wall_seconds;
  j["state_hash"] = hash;
  j["error"] = r.error;
  for (const RunResult::Fluid& f : r.fluid)  // solver/forces/fluid_strength.hpp
    j["fluid"].push_back({{"body", f.body}, {"strength", f.strength}, {"k", f.k}});
  const BuildInfo& b = build_info();
  j["build"] = {{"version", b.version},
                {"commit", b.commit},
                {"compiler", b.compiler},
                {"cxx_flags", b.cxx_flags},
                {"kernel_isa", b.kernel_isa}};
  // Replacement characters for bytes that are not UTF-8 (a scene name from a hostile file).
  file.write_atomic(j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
}

}  // namespace softlab::run
