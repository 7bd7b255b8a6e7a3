// SPDX-License-Identifier: MIT
// softlab list: what is built in, read from each concept's own table.
#include "commands.hpp"
#include "lab/studies.hpp"
#include "neighbors/neighbor_search.hpp"
#include "solver/forces/force_terms.hpp"
#include "solver/integrators/integrator.hpp"
#include "solver/kernels/phase_times.hpp"
#include "solver/measures/frame_stats.hpp"
#include "solver/scene/builtin_scenes.hpp"
#include "solver/scene/schema.hpp"

#include <cstdio>
#include <memory>

namespace softlab::cli {

namespace {

void list_scenes() {
  std::printf("scenes (built in; also any .toml file path):\n");
  for (const BuiltinScene& b : builtin_scenes()) {
    std::string description;
    try {
      description = parse_scene(b.text, b.name, mesh_dir()).description;
    } catch (const std::exception& e) {
      description = std::string("(cannot be read: ") + e.what() + ")";
    }
    std::printf("  %-20s %s\n", std::string(b.name).c_str(), description.c_str());
    const auto cases = scene_cases(b.name);
    if (!cases.empty()) {
      std::string names;
      for (const auto& c : cases) names += (names.empty() ? "" : ",") + c;
      std::printf("  %-20s cases (--set case=...): %s\n", "", names.c_str());
    }
  }
}

template <class Table>
void list_table(const char* title, const Table& table) {
  std::printf("%s:\n", title);
  for (const auto& e : table) std::printf("  %-20s %s\n", std::string(e.name).c_str(), std::string(e.doc).c_str());
}

int list_all() {
  list_scenes();
  std::printf("presets (seed 3.3; softlab run SCENE --preset NAME, or --set preset=NAME):\n");
  for (const Preset& p : presets())
    std::printf("  %-18s %-6s a=%g b=%g g=%g d=%g  on '%s': %s\n", std::string(p.name).c_str(),
                std::string(p.section).c_str(), p.weights.alpha, p.weights.beta, p.weights.gamma, p.weights.delta,
                std::string(p.scene).c_str(), std::string(p.model).c_str());
  list_table("force terms (eq. 3.1, in order; --force-budget measures each)", kForceTerms);
  if (added_terms().size() > 0)
    list_table("added force terms (registered by this program; a body's added_term, weighted by epsilon)",
               added_terms());
  list_table("integrators", integrators());
  list_table("neighbour-search backends", neighbors::backends());
  list_table("mesh generators", generators());
  list_table("collider types", collider_types());
  list_table("accuracy studies", lab::studies());
  return 0;
}

int list_keys() {
  std::printf("%-32s %-16s %-12s %-8s %-22s %s\n", "key", "--set", "type", "unit", "default", "what");
  for (const KeyInfo& k : scene_keys()) {
    std::string what(k.doc);
    if (!k.choices.empty()) what += " (" + k.choices + ")";
    if (!k.applies_to.empty()) what += " [" + std::string(k.applies_to) + " colliders]";
    std::printf("%-32s %-16s %-12s %-8s %-22s %s\n", k.path.c_str(), std::string(k.short_name).c_str(),
                std::string(type_name(k.type)).c_str(), std::string(k.unit).c_str(), k.default_text.c_str(),
                what.c_str());
  }
  return 0;
}

int list_columns() {
  std::printf("the per-frame CSV: frame, then\n");
  for (const MeasureInfo& m : kMeasures) {
    std::printf("  %-20s %s\n", std::string(m.name).c_str(), std::string(m.doc).c_str());
    if (&m == &kMeasures[static_cast<std::size_t>(Measure::contacts)])
      for (std::string_view p : kPhaseNames)
        std::printf("  ms_%-17s wall time of the frame's %s phase, ms\n", std::string(p).c_str(),
                    std::string(p).c_str());
  }
  return 0;
}

}  // namespace

Handler add_list(CLI::App& sub) {
  auto keys = std::make_shared<bool>(false);
  auto columns = std::make_shared<bool>(false);
  sub.add_flag("--keys", *keys, "Every scene key: path, --set name, type, unit, default, meaning");
  sub.add_flag("--columns", *columns, "Every column of the per-frame CSV");
  return [keys, columns] { return *keys ? list_keys() : *columns ? list_columns() : list_all(); };
}

}  // namespace softlab::cli
