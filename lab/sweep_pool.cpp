// SPDX-License-Identifier: MIT
#include "lab/sweep_pool.hpp"

#include "core/files.hpp"
#include "core/locks.hpp"
#include "core/types.hpp"

#if SOFTLAB_HAVE_MPI
#include <mpi.h>
#endif

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <exception>
#include <map>
#include <mutex>
#include <ostream>
#include <set>
#include <sstream>
#include <thread>

namespace softlab::lab {

namespace fs = std::filesystem;

namespace {

// Hands out the runs of `todo` in order and keeps the runs in flight per rank.
class Queue {
 public:
  Queue(const std::vector<std::size_t>& todo, const std::function<bool()>& stop) : todo_(todo), stop_(stop) {}

  // The next run for `rank`, or -1 when there is none (or a stop was asked for, or a run failed).
  long take(int rank) {
    const std::lock_guard lock(mutex_);
    if (failure_ || stop_() || next_ >= todo_.size()) return -1;
    const std::size_t run = todo_[next_++];
    flight_[rank].insert(run);
    return static_cast<long>(run);
  }
  // Records `o` as finished by `rank` and passes it on, one call at a time.
  void finish(const RunOutput& o, int rank, bool many_ranks, const RunFinished& finished) {
    const std::lock_guard lock(mutex_);
    flight_[rank].erase(o.run);
    finished(o, rank, many_ranks ? in_flight() : std::string());
  }
  std::string in_flight() const {
    std::string s;
    for (const auto& [rank, runs] : flight_) {
      if (runs.empty()) continue;
      s.append(s.empty() ? "r" : ", r").append(std::to_string(rank)).append(":");
      for (std::size_t r : runs) s.append(" ").append(std::to_string(r));
    }
    return s.empty() ? "none" : s;
  }
  bool stopped() const { return stop_(); }
  std::mutex& mutex() { return mutex_; }
  // A run that threw (a full disk, a file that cannot be made): no run is handed out after it,
  // and the first such error is rethrown once every slot has stopped.
  void fail(std::exception_ptr e) {
    const std::lock_guard lock(mutex_);
    if (!failure_) failure_ = std::move(e);
  }
  void rethrow() const {
    if (failure_) std::rethrow_exception(failure_);
  }

 private:
  const std::vector<std::size_t>& todo_;
  const std::function<bool()>& stop_;
  std::mutex mutex_;
  std::size_t next_ = 0;
  std::map<int, std::set<std::size_t>> flight_;
  std::exception_ptr failure_;
};

// `slots` threads of rank 0 taking runs from the queue until it is empty.
std::vector<std::thread> local_slots(Queue& q, int slots, const fs::path& out, const ExecuteRun& execute,
                                     const RunFinished& finished, bool many_ranks) {
  std::vector<std::thread> threads;
  for (int s = 0; s < slots; ++s)
    threads.emplace_back([&q, &out, &execute, &finished, many_ranks] {
      try {
        for (long k; (k = q.take(0)) >= 0;)
          q.finish(execute(static_cast<std::size_t>(k), out, false), 0, many_ranks, finished);
      } catch (...) {  // never past the thread: std::terminate would lose the message and the status
        q.fail(std::current_exception());
      }
    });
  return threads;
}

#if SOFTLAB_HAVE_MPI
constexpr int kRequest = 1, kAssign = 2, kDone = 3;

void put(std::string& b, const std::string& s) {
  const std::uint64_t n = s.size();
  b.append(reinterpret_cast<const char*>(&n), sizeof n);
  b += s;
}

std::string take_field(const std::string& b, std::size_t& at) {
  std::uint64_t n = 0;
  if (at + sizeof n > b.size()) throw IoError("sweep: a malformed result message from another rank");
  std::memcpy(&n, b.data() + at, sizeof n);
  at += sizeof n;
  if (at + n > b.size()) throw IoError("sweep: a malformed result message from another rank");
  std::string s = b.substr(at, n);
  at += n;
  return s;
}

std::string encode(const RunOutput& o) {
  std::string b;
  put(b, std::to_string(o.run));
  put(b, o.row);
  put(b, o.note);
  put(b, std::to_string(o.files.size()));
  for (const RunOutput::File& f : o.files) put(b, f.name), put(b, f.bytes);
  return b;
}

RunOutput decode(const std::string& b) {
  RunOutput o;
  std::size_t at = 0;
  o.run = std::stoul(take_field(b, at));
  o.row = take_field(b, at);
  o.note = take_field(b, at);
  o.files.resize(std::stoul(take_field(b, at)));
  for (RunOutput::File& f : o.files) f.name = take_field(b, at), f.bytes = take_field(b, at);
  return o;
}

// Rank 0: its own slots, and the answers to the other ranks' requests, until each said done.
// A stop (Ctrl-C, or mpirun's SIGTERM when another rank died) is reported once with the runs
// each rank held, which --resume will redo.
void serve(Queue& q, int slots, const fs::path& out, const ExecuteRun& execute, const RunFinished& finished, int size,
           std::ostream& log) {
  std::vector<std::thread> locals = local_slots(q, slots, out, execute, finished, true);
  bool told = false;
  for (int done = 0; done < size - 1;) {
    int flag = 0;
    MPI_Status st;
    MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
    if (!flag) {  // polling, not a blocking receive, which would spin a core the runs need
      if (!told && q.stopped()) {
        const std::lock_guard lock(q.mutex());
        log << "sweep: stopping; runs in flight (redone by --resume): " << q.in_flight() << "\n" << std::flush;
        told = true;
      }
      std::this_thread::sleep_for(std::chrono::microseconds(200));
      continue;
    }
    int count = 0;
    MPI_Get_count(&st, MPI_BYTE, &count);
    std::string buf(static_cast<std::size_t>(count), '\0');
    MPI_Recv(buf.data(), count, MPI_BYTE, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (st.MPI_TAG == kDone) {
      ++done;
      continue;
    }
    if (!buf.empty()) {
      try {
        const RunOutput o = decode(buf);
        const files::Folder folder = files::Folder::user(out);
        for (const RunOutput::File& f : o.files)
          files::Output::in(folder, f.name).write_atomic(f.bytes);  // a name, never a path
        q.finish(o, st.MPI_SOURCE, true, finished);
      } catch (...) {
        q.fail(std::current_exception());  // the other ranks are told there is no more work, then it is rethrown
      }
    }
    const std::int64_t next = q.take(st.MPI_SOURCE);
    MPI_Send(&next, 1, MPI_INT64_T, st.MPI_SOURCE, kAssign, MPI_COMM_WORLD);
  }
  for (auto& t : locals) t.join();
  q.rethrow();
}

// Ranks 1..P-1: `slots` runs at once, each asked of rank 0 and its result sent back with the
// next request. Files are written to a private scratch folder of this machine (mkdtemp, removed
// at the end and, if this rank is killed, by the next sweep on the machine) and sent, then
// deleted. A run that throws here ends the whole job: MPI_Abort with the run's exit status.
void work(int slots, const ExecuteRun& execute) {
  const files::ScratchFolder folder("softlab-sweep");
  const fs::path scratch = folder.folder().path();
  const auto request = [](const std::string& payload) {
    MPI_Send(payload.data(), static_cast<int>(payload.size()), MPI_BYTE, 0, kRequest, MPI_COMM_WORLD);
    std::int64_t next = -1;
    MPI_Recv(&next, 1, MPI_INT64_T, 0, kAssign, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    return next;
  };
  std::mutex mutex;
  std::condition_variable ready;
  std::deque<RunOutput> results;
  std::vector<std::thread> threads;
  int active = 0;
  const auto start = [&](std::int64_t k) {
    ++active;
    threads.emplace_back([&, k] {
      try {
        RunOutput o = execute(static_cast<std::size_t>(k), scratch, true);
        const std::lock_guard lock(mutex);
        results.push_back(std::move(o));
        ready.notify_one();
      } catch (const std::exception& e) {
        const bool io = dynamic_cast<const IoError*>(&e) != nullptr;
        std::fprintf(stderr, "softlab: rank %d, run %lld: %s%s\n", mpi_world().rank, static_cast<long long>(k),
                     io ? "I/O error: " : "error: ", e.what());
        MPI_Abort(MPI_COMM_WORLD, io ? 5 : 1);
      }
    });
  };
  for (int s = 0; s < slots; ++s) {
    const std::int64_t k = request({});
    if (k < 0) break;
    start(k);
  }
  while (active > 0) {
    std::unique_lock lock(mutex);
    ready.wait(lock, [&] { return !results.empty(); });
    const RunOutput o = std::move(results.front());
    results.pop_front();
    lock.unlock();
    --active;
    if (const std::int64_t k = request(encode(o)); k >= 0) start(k);
  }
  for (auto& t : threads) t.join();
  MPI_Send(nullptr, 0, MPI_BYTE, 0, kDone, MPI_COMM_WORLD);
}

bool launched_by_mpirun() {
  return std::getenv("OMPI_COMM_WORLD_SIZE") || std::getenv("PMIX_RANK") || std::getenv("PMI_SIZE");
}
#endif

}  // namespace

const MpiWorld& mpi_world() {
  static const MpiWorld world = [] {
    MpiWorld w;
#if SOFTLAB_HAVE_MPI
    if (!launched_by_mpirun()) return w;
    int provided = 0;
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
    MPI_Comm_rank(MPI_COMM_WORLD, &w.rank);
    MPI_Comm_size(MPI_COMM_WORLD, &w.size);
    MPI_Comm local;
    MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &local);
    MPI_Comm_size(local, &w.local_size);
    MPI_Comm_free(&local);
    std::atexit([] {
      int finalized = 0;
      MPI_Finalized(&finalized);
      if (!finalized) MPI_Finalize();
    });
#endif
    return w;
  }();
  return world;
}

void run_pool(const std::vector<std::size_t>& todo, int slots, const fs::path& out, const ExecuteRun& execute,
              const RunFinished& finished, const std::function<bool()>& stop, std::ostream& log) {
  const MpiWorld& world = mpi_world();
  Queue q(todo, stop);
#if SOFTLAB_HAVE_MPI
  if (world.size > 1) {
    if (world.rank == 0)
      serve(q, slots, out, execute, finished, world.size, log);
    else
      work(slots, execute);
    return;
  }
#endif
  (void)world;
  (void)log;
  for (auto& t : local_slots(q, slots, out, execute, finished, false)) t.join();
  q.rethrow();
}

}  // namespace softlab::lab
