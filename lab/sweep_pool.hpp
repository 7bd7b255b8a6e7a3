// SPDX-License-Identifier: MIT
// Where a sweep's runs execute: threads of this process, or also the other ranks of an MPI job
// (`mpirun -np P softlab sweep ...`). Rank 0 hands out the next run to whichever slot is free
// first, its own or another rank's (long and short runs mix), and receives each remote run's
// files and summary row over MPI, so the ranks need no shared file system. Every rank runs
// `slots` runs at once.
//
// Only rank 0 and threads of the calling process touch the sweep's folder. Without MPI (not
// built, or not launched by mpirun) the world is one rank.
#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

namespace softlab::lab {

struct MpiWorld {
  int rank = 0;
  int size = 1;
  int local_size = 1;  // ranks on this machine (they share its cores)
};

// Initialises MPI (once, thread level "funneled") when the process was started by mpirun, and
// finalises it at exit; otherwise the one-rank world.
[[nodiscard]] const MpiWorld& mpi_world();

// What one finished run leaves: its summary row (sweeps), a text for the log, and its files.
struct RunOutput {
  struct File {
    std::string name;   // inside the output folder
    std::string bytes;  // filled only for a run done on another rank
  };
  std::size_t run = 0;
  std::string row;
  std::string note;  // "alpha=2: completed, 60 frames, V/V0 1.003", or a study's table
  std::vector<File> files;
};

// Runs `run` with its files in `dir`; with `read_back`, returns their bytes in the output (and
// deletes them: `dir` is then another rank's scratch folder).
using ExecuteRun = std::function<RunOutput(std::size_t run, const std::filesystem::path& dir, bool read_back)>;
// Called on rank 0, one call at a time, once per finished run, with the rank that ran it and
// the runs still in flight ("r0: 3 4, r1: 7"; empty in a one-rank world).
using RunFinished = std::function<void(const RunOutput&, int rank, const std::string& in_flight)>;

// Runs every index of `todo` on `slots` slots of each rank. Rank 0 writes remote runs' files
// into `out` before calling `finished`. Stops handing out runs once `stop()` says so. A run that
// throws stops the handing out too; once every slot is idle, its exception is rethrown here. On
// ranks other than 0, `todo` and `finished` are not used.
void run_pool(const std::vector<std::size_t>& todo, int slots, const std::filesystem::path& out,
              const ExecuteRun& execute, const RunFinished& finished, const std::function<bool()>& stop,
              std::ostream& log);

}  // namespace softlab::lab
