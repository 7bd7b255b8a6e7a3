// SPDX-License-Identifier: MIT
// softlab_counts: the fixed workloads of the instruction-count gate (tools/perf_gate.py --counts).
//
//   softlab_counts WORKLOAD     run it once on one thread; print its result's hash
//   softlab_counts --list       the workloads, one per line: name, tab, what it does
//
// Each workload runs in its own process under `valgrind --tool=cachegrind`, which counts every
// instruction the process executes, set-up included; so each one does enough of its measured
// work that the set-up is a small share of its count (`startup` alone is the floor). The
// printed hash of the result lets the gate tell "same work, more instructions" from "different
// work": a deliberate change of the answer shows as a changed hash beside the counts.
//
// Paths are relative to the repository root, where the gate runs every workload (with
// SOFTLAB_MESH_DIR=data/meshes), so that the checkout's location cannot move a count.
//
// Built portable (-DSOFTLAB_NATIVE=OFF, the `counts` preset), because Valgrind 3.19 does not
// decode AVX-512.
#include "bench/bench_points.hpp"
#include "core/hash.hpp"
#include "neighbors/neighbor_search.hpp"
#include "run/thread_limit.hpp"
#include "solver/scene/library.hpp"
#include "solver/scene/scene.hpp"
#include "solver/world/world.hpp"

#include <cstdint>
#include <cstdio>
#include <exception>
#include <functional>
#include <string>
#include <vector>

namespace softlab::bench {
namespace {

// The project's FNV-1a (core/hash.hpp) over the 8 bytes of v.
std::uint64_t mix(std::uint64_t h, std::uint64_t v) { return fnv1a_u64(v, h); }

constexpr std::uint64_t kSeed = kFnvPublishedOffset;  // the workloads' recorded hashes start here

// One build and all-points query of n points after they moved once from their first frame.
std::uint64_t neighbour_frame(std::string_view backend, std::size_t n) {
  const MovingPoints m = moving_points(n, 30.0, 2);
  auto search = neighbors::make_neighbor_search<double>(backend);
  search->build(m.frames[1], m.radius);
  Csr lists;
  search->query_all(lists);
  std::uint64_t h = mix(kSeed, lists.items.size());
  for (Index j : lists.items) h = mix(h, j);
  return h;
}

// `steps` steps of a scene built in memory (its set-up is part of the count).
std::uint64_t scene_steps(Scene scene, int steps) {
  World<double> world(scene);
  for (int k = 0; k < steps; ++k) world.step();
  return world.state_hash();
}

Scene builtin(const char* name, const char* integrator = nullptr) {
  Scene s = load_scene(name);
  if (integrator) s.integrator = integrator;
  return s;
}

// The wine-glass scene file read from disk and parsed (TOML, schema), 20 times.
std::uint64_t scene_reads() {
  std::uint64_t h = kSeed;
  for (int k = 0; k < 20; ++k) {
    const Scene s = load_scene("data/scenes/wine_glass.toml");
    h = mix(h, s.bodies.size() + 16 * s.colliders.size());
  }
  return h;
}

struct Workload {
  std::string name;
  std::string doc;
  std::function<std::uint64_t()> run;
};

std::vector<Workload> workloads() {
  std::vector<Workload> w{
      {"startup", "nothing: process start, TBB and library set-up, exit (the floor of every count)",
       [] { return kSeed; }},
      {"scene_read", "the wine-glass scene file read and parsed, 20 times", scene_reads},
      {"default/steps:20", "the default scene (1,986-point sphere, grid): built, then 20 steps",
       [] { return scene_steps(builtin("default"), 20); }},
      {"wine_glass/steps:20", "the wine-glass scene, exact glass (triangles mode): built, then 20 steps",
       [] { return scene_steps(builtin("wine_glass"), 20); }},
      {"backward_euler/steps:5", "the default scene with backward Euler: built, then 5 steps",
       [] { return scene_steps(builtin("default", "backward_euler"), 5); }},
      {"space_blobs/blobs:16/steps:320",
       "16 space blobs through the dynamic grid: built, then 320 steps (contacts from about step 280)",
       [] { return scene_steps(space_blobs_scene(16), 320); }},
  };
  // Brute force stops at 6,000 points: at 100,000 it is 5·10⁹ distance tests, hours under
  // cachegrind.
  for (const neighbors::BackendInfo& info : neighbors::backends())
    for (std::size_t n : {6000, 100000})
      if (n <= 6000 || info.name != "brute") {
        const std::string backend(info.name);
        w.push_back({"neighbors/" + backend + "/points:" + std::to_string(n),
                     "one build and all-points query of " + std::to_string(n) + " moved points, ~30 neighbours each",
                     [backend, n] { return neighbour_frame(backend, n); }});
      }
  return w;
}

}  // namespace
}  // namespace softlab::bench

int main(int argc, char** argv) {
  using namespace softlab::bench;
  const std::vector<Workload> all = workloads();
  const std::string arg = argc == 2 ? argv[1] : "";
  if (arg == "--list") {
    for (const Workload& w : all) std::printf("%s\t%s\n", w.name.c_str(), w.doc.c_str());
    return 0;
  }
  for (const Workload& w : all)
    if (w.name == arg) {
      try {
        const softlab::ThreadLimit one(1);
        std::printf("%s %016llx\n", w.name.c_str(), static_cast<unsigned long long>(w.run()));
        return 0;
      } catch (const std::exception& e) {
        std::fprintf(stderr, "softlab_counts: %s: %s\n", w.name.c_str(), e.what());
        return 1;
      }
    }
  std::fprintf(stderr, "usage: softlab_counts WORKLOAD | --list\n%s\n",
               arg.empty() ? "" : ("softlab_counts: no workload named '" + arg + "'").c_str());
  return 2;
}
