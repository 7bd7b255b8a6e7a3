// SPDX-License-Identifier: MIT
#include "lab/studies.hpp"

#include "core/files.hpp"
#include "lab/sweep_pool.hpp"
#include "run/stop_signal.hpp"

#include <tbb/task_arena.h>

#include <algorithm>
#include <array>
#include <numeric>
#include <ostream>
#include <sstream>
#include <string>
#include <thread>

namespace softlab::lab {

namespace {
constexpr std::array<StudyInfo, 5> kStudies{{
    {"error", error_study, "error against a converged reference and cost per step, per integrator and step"},
    {"stability", stability_study, "largest stable step against spring stiffness 10 ... 10^9, per integrator"},
    {"drift", drift_study, "energy and volume of an undamped closed body over 100,000 steps"},
    {"precision", precision_study, "float against double: error and speed on the same cases"},
    {"variants", variants_study, "the seed's model variants against the consistent forms"},
}};
}  // namespace

std::span<const StudyInfo> studies() { return kStudies; }

const StudyInfo& find_study(std::string_view name) {
  if (const StudyInfo* s = try_named(kStudies, name)) return *s;
  throw UsageError("unknown study '" + std::string(name) + "' (expected one of: " + joined_names(kStudies) + ", all)");
}

int run_studies(std::span<const StudyInfo* const> chosen, const StudyOptions& o, std::ostream& log) {
  const MpiWorld& world = mpi_world();
  if (world.size == 1) {
    for (const StudyInfo* s : chosen) s->run(o, log);
    return 0;
  }
  const int threads = std::max(1, int(std::max(1u, std::thread::hardware_concurrency())) / world.local_size);
  const ExecuteRun execute = [&](std::size_t k, const std::filesystem::path& dir, bool read_back) {
    StudyOptions mine = o;
    mine.out = read_back ? dir / ("study" + std::to_string(k)) : dir;  // its own scratch folder
    std::ostringstream table;
    tbb::task_arena arena(threads);
    arena.execute([&] { chosen[k]->run(mine, table); });
    RunOutput out{k, "", table.str(), {}};
    if (read_back) {
      const files::Folder scratch = files::Folder::user(mine.out);
      for (const auto& e : std::filesystem::directory_iterator(mine.out))
        out.files.push_back({e.path().filename().string(), scratch.take(e.path().filename().string())});
      std::filesystem::remove(mine.out);
    }
    return out;
  };
  std::vector<std::size_t> todo(chosen.size());
  std::iota(todo.begin(), todo.end(), std::size_t{0});
  const RunFinished finished = [&](const RunOutput& out, int rank, const std::string&) {
    log << out.note << "accuracy: study '" << chosen[out.run]->name << "' done on rank " << rank << "\n" << std::flush;
  };
  if (world.rank == 0) std::filesystem::create_directories(o.out);
  install_stop_handlers();
  run_pool(
      todo, 1, o.out, execute, finished, [] { return stop_requested() != 0; }, log);
  return world.rank;
}

}  // namespace softlab::lab
