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
  for (const auto& [body, m] : r.meshes) {  // solver/mesh/mesh_report.hpp
    nlohmann::ordered_json e{{"body", body},
                             {"points", m.points},
                             {"edges", m.edges},
                             {"triangles", m.triangles},
                             {"components", m.components},
                             {"closed", m.closed},
                             {"boundary_loops", m.loops},
                             {"nonmanifold_edges", m.nonmanifold_edges},
                             {"degenerate_triangles", m.degenerate_triangles},
                             {"duplicate_points", m.duplicate_points},
                             {"miswound_triangles", m.miswound},
                             {"volume", m.volume},
                             {"mean_edge", m.mean_edge},
                             {"repairs", m.repairs}};
    if (m.has_sph) e["sph"] = {{"h", m.sph_h}, {"mean_neighbours", m.sph_mean}, {"max_neighbours", m.sph_max}};
    j["meshes"].push_back(std::move(e));
  }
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
