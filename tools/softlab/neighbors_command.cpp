// SPDX-License-Identifier: MIT
// softlab neighbors: every pair within a radius in the user's own points, with one backend or
// all of them side by side (each checked against brute force).
#include "commands.hpp"
#include "core/activity.hpp"
#include "core/files.hpp"
#include "neighbors/neighbor_search.hpp"
#include "run/search_timing.hpp"
#include "run/thread_limit.hpp"
#include "solver/mesh/mesh_io.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>

namespace softlab::cli {

namespace {

struct NeighborArgs {
  std::string file;
  std::string backend = "grid";
  double radius = 0;
  std::string pairs;
  int threads = 0;
  int repeat = 3;
  std::string precision = "double";
};

struct BackendRun {
  std::string name;
  Csr lists;
  double best_ms = std::numeric_limits<double>::infinity();  // build + query_all, best of the repeats
  std::size_t memory = 0;
};

template <class Real>
BackendRun run_backend(std::string_view name, std::span<const Vec3<Real>> pts, Real radius, int repeat) {
  const Activity doing("searching " + std::to_string(pts.size()) + " points with " + std::string(name));
  BackendRun r;
  r.name = std::string(name);
  auto search = neighbors::make_neighbor_search<Real>(name);
  for (int k = 0; k < repeat; ++k)
    r.best_ms = std::min(r.best_ms, 1e3 * timed_search(*search, pts, radius, r.lists).total());
  r.memory = search->memory_bytes();
  return r;
}

std::size_t pair_count(const Csr& lists) { return lists.items.size() / 2; }

void write_pairs(const std::filesystem::path& file, const Csr& lists) {
  std::string out = "i,j\n";
  char buf[32];
  for (std::size_t i = 0; i < lists.rows(); ++i)
    for (Index j : lists.row(i))
      if (j > i) {
        const int len = std::snprintf(buf, sizeof buf, "%zu,%u\n", i, j);
        out.append(buf, static_cast<std::size_t>(len));
      }
  files::Output::user(file).write_atomic(out);
  std::printf("pairs: %s\n", file.string().c_str());
}

template <class Real>
int compare_all(const NeighborArgs& a, std::span<const Vec3<Real>> pts, Real radius) {
  const BackendRun reference = run_backend<Real>("brute", pts, radius, a.repeat);
  std::printf("%-14s %12s %14s %12s %s\n", "backend", "ms", "memory_bytes", "pairs", "agrees_with_brute");
  int disagreements = 0;
  for (const neighbors::BackendInfo& b : neighbors::backends()) {
    const BackendRun r = b.name == "brute" ? reference : run_backend<Real>(b.name, pts, radius, a.repeat);
    const bool same = r.lists.offsets == reference.lists.offsets && r.lists.items == reference.lists.items;
    disagreements += same ? 0 : 1;
    std::printf("%-14s %12.3f %14zu %12zu %s\n", r.name.c_str(), r.best_ms, r.memory, pair_count(r.lists),
                same ? "yes" : "NO");
  }
  if (!a.pairs.empty()) write_pairs(a.pairs, reference.lists);
  if (disagreements) {
    std::fprintf(stderr, "softlab: %d backend(s) disagree with brute\n", disagreements);
    return 4;
  }
  return 0;
}

template <class Real>
int neighbors_with(const NeighborArgs& a) {
  const std::vector<Vec3d> input = read_point_set(a.file);
  std::vector<Vec3<Real>> pts(input.size());
  for (std::size_t i = 0; i < input.size(); ++i) pts[i] = input[i].cast<Real>();
  const Real radius = static_cast<Real>(a.radius);
  std::printf("%zu points from %s, radius %g, %s\n", pts.size(), a.file.c_str(), a.radius,
              sizeof(Real) == 4 ? "float" : "double");
  if (a.backend == "all") return compare_all<Real>(a, pts, radius);
  const BackendRun r = run_backend<Real>(a.backend, pts, radius, a.repeat);
  std::printf("backend %s: %zu pairs, %.2f neighbours per point, %.3f ms (build + query, best of %d), %zu bytes\n",
              r.name.c_str(), pair_count(r.lists),
              pts.empty() ? 0.0 : double(r.lists.items.size()) / double(pts.size()), r.best_ms, a.repeat, r.memory);
  if (!a.pairs.empty()) write_pairs(a.pairs, r.lists);
  return 0;
}

int neighbors_command(const NeighborArgs& a) {
  if (!(a.radius > 0) || !std::isfinite(a.radius))
    throw UsageError("--radius must be positive and finite (got " + std::to_string(a.radius) + ")");
  if (a.backend != "all") {  // before reading the file
    try {
      (void)neighbors::find_backend(a.backend);
    } catch (const InputError& e) {
      throw UsageError(std::string("--backend: ") + e.what());
    }
  }
  files::IoPlan plan;
  plan.input(a.file, "the point file");
  plan.output(a.pairs, "--pairs");
  plan.check();
  const ThreadLimit limit(a.threads);
  return a.precision == "float" ? neighbors_with<float>(a) : neighbors_with<double>(a);
}

}  // namespace

Handler add_neighbors(CLI::App& sub) {
  auto a = std::make_shared<NeighborArgs>();
  sub.add_option("file", a->file, "Points: CSV (x,y,z per line), PLY or OBJ (vertices)")->required();
  sub.add_option("--radius", a->radius, "Search radius (|p_i - p_j| <= radius)")->required();
  sub.add_option("--backend", a->backend, "Backend name, or 'all' to compare every backend with brute")
      ->capture_default_str();
  sub.add_option("--pairs", a->pairs, "Write the pairs i,j (i < j, sorted) to this CSV");
  add_threads_option(sub, a->threads);
  sub.add_option("--repeat", a->repeat, "Timed repetitions (the best is reported)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  add_precision_option(sub, a->precision);
  add_limit_option(sub);
  return [a] { return neighbors_command(*a); };
}

}  // namespace softlab::cli
