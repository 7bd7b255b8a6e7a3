// SPDX-License-Identifier: MIT
#include "lab/sweep.hpp"

#include "core/activity.hpp"
#include "core/files.hpp"
#include "core/hash.hpp"
#include "core/limits.hpp"
#include "core/locks.hpp"
#include "lab/sweep_files.hpp"
#include "lab/sweep_pool.hpp"
#include "run/csv.hpp"
#include "run/run_loop.hpp"
#include "run/stop_signal.hpp"
#include "solver/forces/pressure_force.hpp"
#include "solver/scene/builtin_scenes.hpp"
#include "solver/world/world.hpp"

#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <functional>
#include <map>
#include <ostream>
#include <set>
#include <sstream>
#include <thread>

namespace softlab::lab {

namespace {

// The number of runs, checked against the runs limit before any is planned.
std::size_t run_count(const std::vector<SweepAxis>& axes) {
  double n = 1;
  for (const SweepAxis& a : axes) n *= static_cast<double>(a.values.size());
  check_limit(LimitKind::runs, n, "sweep: the product of the --set lists");
  return static_cast<std::size_t>(n);
}

std::vector<std::vector<Override>> product(const std::vector<SweepAxis>& axes) {
  std::vector<std::vector<Override>> out{{}};
  for (const SweepAxis& a : axes) {
    std::vector<std::vector<Override>> next;
    for (const auto& prefix : out)
      for (const std::string& v : a.values) {
        auto row = prefix;
        row.push_back({a.key, v});
        next.push_back(std::move(row));
      }
    out = std::move(next);
  }
  return out;
}

double rest_volume_of(const Scene& scene) {
  World<double> w(scene);
  double v = 0;
  for (const auto& b : w.bodies()) v += static_cast<double>(b.rest_volume());
  return v;
}

// With --force-budget: each term's mean share of the terms' summed RMS over the run, and the ms
// per frame of the phases that compute it (run/budget_table.hpp).
std::string budget_columns() {
  std::string out;
  for (const ForceTermInfo& t : kForceTerms) out.append(",share_").append(t.name);
  for (const ForceTermInfo& t : kForceTerms) out.append(",term_ms_").append(t.name);
  return out;
}

std::string summary_row(const SweepRun& r, std::size_t axes, bool budget) {
  std::string row = std::to_string(r.index);
  for (std::size_t k = 0; k < axes; ++k) row.append(",").append(r.assignment[k].value);
  row.append(",");
  row += join(std::string(run_status(r.result)), std::to_string(r.result.frames_done), num(r.result.wall_seconds),
              num(r.rest_volume), summary_fields(r.result.measures, r.rest_volume));
  if (budget)
    for (const auto* values : {&r.result.budget_share, &r.result.budget_ms})
      for (double v : *values) row.append(",").append(num(v));
  row.append(",").append(join(csv_quoted(r.csv.filename().string()), csv_quoted(r.result.error)));
  return row;
}

// The sweep's closing force budget: each term's share over the runs (median, min-max), its ms
// per frame, and in how many runs it stayed under 1 % (what --force-budget's runs each print).
class BudgetRollup {
 public:
  explicit BudgetRollup(const std::string& header) {
    const std::vector<std::string> names = csv_fields(header);
    for (std::size_t t = 0; t < kForceTermCount; ++t) {
      const auto at = [&](const std::string& n) {
        return std::size_t(std::find(names.begin(), names.end(), n) - names.begin());
      };
      share_col_[t] = at("share_" + std::string(kForceTerms[t].name));
      ms_col_[t] = at("term_ms_" + std::string(kForceTerms[t].name));
    }
  }
  void add(const std::vector<std::string>& fields) {
    for (std::size_t t = 0; t < kForceTermCount; ++t)
      if (share_col_[t] < fields.size() && ms_col_[t] < fields.size()) {
        share_[t].push_back(std::strtod(fields[share_col_[t]].c_str(), nullptr));
        ms_[t].push_back(std::strtod(fields[ms_col_[t]].c_str(), nullptr));
      }
  }
  void print(std::ostream& log) const {
    if (share_[0].empty()) return;
    char line[256];
    std::snprintf(line, sizeof line,
                  "sweep: force budget over %zu run(s) (share of the terms' summed RMS):\n  %-10s %22s %12s %14s\n",
                  share_[0].size(), "term", "share median (min-max)", "ms/frame", "runs under 1 %");
    log << line;
    for (std::size_t t = 0; t < kForceTermCount; ++t) {
      std::vector<double> s = share_[t], m = ms_[t];
      std::sort(s.begin(), s.end());
      std::sort(m.begin(), m.end());
      const auto under = std::count_if(s.begin(), s.end(), [](double v) { return v < 0.01; });
      std::snprintf(line, sizeof line, "  %-10s %7.2f%% (%.2f-%.2f%%) %12.3f %8td of %zu\n",
                    std::string(kForceTerms[t].name).c_str(), 100 * s[s.size() / 2], 100 * s.front(), 100 * s.back(),
                    m[m.size() / 2], under, s.size());
      log << line;
    }
  }

 private:
  std::array<std::size_t, kForceTermCount> share_col_{}, ms_col_{};
  std::array<std::vector<double>, kForceTermCount> share_, ms_;
};

}  // namespace

SweepAxis parse_axis(std::string_view text) {
  const Override o = parse_override(text);
  SweepAxis a{o.key, {}};
  // Values are split at the commas outside brackets, so arrays sweep too: gravity=[0,-5,0],[0,-9.81,0].
  std::string v;
  int depth = 0;
  for (std::size_t i = 0; i <= o.value.size(); ++i) {
    const char c = i < o.value.size() ? o.value[i] : ',';
    if (c == ',' && depth == 0) {
      if (v.empty()) throw UsageError("--set " + std::string(text) + ": empty value in the list");
      a.values.push_back(std::move(v));
      v.clear();
      continue;
    }
    depth += c == '[' ? 1 : c == ']' ? -1 : 0;
    if (depth < 0) throw UsageError("--set " + std::string(text) + ": a ']' without its '['");
    v += c;
  }
  if (depth != 0) throw UsageError("--set " + std::string(text) + ": a '[' without its ']'");
  return a;
}

std::string sweep_summary_columns(bool force_budget) {
  return "status,frames_done,wall_seconds,rest_volume," + summary_header() + (force_budget ? budget_columns() : "") +
         ",csv,error";
}

void parse_shard(std::string_view text, SweepOptions& o) {
  const auto slash = text.find('/');
  const auto number = [&](std::string_view t, std::size_t& v) {
    if (t.empty() || t.find_first_not_of("0123456789") != std::string_view::npos || t.size() > 9) return false;
    v = std::stoul(std::string(t));
    return true;
  };
  std::size_t i = 0, n = 0;
  if (slash == std::string_view::npos || !number(text.substr(0, slash), i) || !number(text.substr(slash + 1), n) ||
      n == 0 || i >= n)
    throw UsageError("--shard " + std::string(text) + ": expected I/N with 0 <= I < N (e.g. 0/4)");
  o.shard = i;
  o.shards = n;
}

namespace {

// Every combination, validated before the first run: a typo in the last value must not wait.
std::vector<SweepRun> plan(const SweepOptions& o, std::vector<Scene>& scenes) {
  std::vector<SweepRun> runs;
  runs.reserve(run_count(o.axes));
  for (auto& combo : product(o.axes)) {
    const Activity doing("planning run " + std::to_string(runs.size()) + " of the sweep");
    std::vector<Override> all = o.fixed;
    all.insert(all.end(), combo.begin(), combo.end());
    Scene scene = load_scene(o.scene, all);
    SweepRun r;
    r.index = runs.size();
    r.assignment = combo;
    for (const Override& a : combo) {
      if (!r.label.empty()) r.label.append(" ");
      r.label.append(a.key).append("=").append(a.value);
    }
    // A name, never a path: the swept text made safe, and short enough for any file system (the
    // run index in front keeps it unique when the rest is cut).
    std::string stem = "run" + std::to_string(r.index);
    for (const Override& a : combo) stem.append("_").append(a.key).append("-").append(a.value);
    r.csv = o.out / (files::safe_name(stem, "run", 200) + ".csv");
    r.rest_volume = rest_volume_of(scene);
    runs.push_back(std::move(r));
    scenes.push_back(std::move(scene));
  }
  return runs;
}

// The complete runs already in the summary of `o.out` (resume), by run index: their rows.
std::map<std::size_t, std::string> complete_runs(const SweepOptions& o, const files::Folder& out,
                                                 const std::string& name, const std::string& header,
                                                 const CsvFile::Context& context, std::ostream& log) {
  std::map<std::size_t, std::string> kept;
  if (!out.has(name)) {
    log << "sweep: --resume: no " << (out / name).string() << " yet; every run is to do\n";
    return kept;
  }
  const SummaryFile old = parse_summary(out.read(name), out / name);
  std::vector<std::string> lines;
  for (const auto& [k, v] : context) lines.push_back(std::string("# ").append(k).append(": ").append(v));
  if (const std::string why = sweep_difference(old, header, lines); !why.empty())
    throw InputError("--resume " + o.out.string() + ": " + name + " is of another sweep (" + why +
                     "); give the same scene files, --set, --fix, --frames, --precision and --shard, or another --out");
  for (const SummaryRow& r : old.rows) {
    std::string why;
    if (r.run % o.shards != o.shard) continue;
    if (run_complete(old.header, r.text, out, why))
      kept[r.run] = r.text;
    else
      log << "sweep: --resume: run " << r.run << " is redone: " << why << "\n";
  }
  return kept;
}

// One hash of every input the runs read: the scene's text (a file's bytes, or a built-in's) and
// every mesh file any run reads, so that an edited scene or mesh is another sweep.
std::string input_hash(const SweepOptions& o, const std::vector<Scene>& scenes) {
  std::uint64_t h = kFnvOffset;
  if (const BuiltinScene* b = try_named(builtin_scenes(), o.scene)) h = fnv1a(b->text, h);
  std::set<std::filesystem::path> files;
  for (const Scene& s : scenes)
    for (const auto& [file, what] : scene_inputs(s)) files.insert(file);
  for (const std::filesystem::path& f : files) h = fnv1a(files::read_file(f), h);
  char text[32];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(h));
  return text;
}

// The summary's # lines: with the header they name the sweep, so a resume or a merge can tell
// another sweep's files from this one's: the scene and what it read, the values, and every
// option that changes a run's rows.
CsvFile::Context summary_context(const SweepOptions& o, const std::vector<Scene>& scenes, std::size_t runs) {
  CsvFile::Context context{{"study", "sweep"}, {"scene", o.scene}, {"inputs", input_hash(o, scenes)}};
  context.emplace_back("frames", o.run.frames >= 0 ? std::to_string(o.run.frames) : std::string("the scene's"));
  context.emplace_back("precision", o.run.single_precision ? "float" : "double");
  for (const Override& f : o.fixed) context.emplace_back("set", f.key + "=" + f.value);
  for (const SweepAxis& a : o.axes) {
    std::string values;
    for (const std::string& v : a.values) values.append(values.empty() ? "" : ",").append(v);
    context.emplace_back("axis", a.key + "=" + values);
  }
  context.emplace_back("runs", std::to_string(runs));
  if (o.shards > 1) context.emplace_back("shard", std::to_string(o.shard) + "/" + std::to_string(o.shards));
  return context;
}

// Runs `r` with its files in `dir`: the sweep's folder, or another rank's scratch folder, from
// which `read_back` takes the files' bytes (and deletes them) to send to rank 0.
RunOutput execute_run(const SweepOptions& o, SweepRun& r, const Scene& scene, const std::filesystem::path& dir,
                      bool read_back, int threads) {
  RunOptions ro = o.run;
  ro.owned_outputs = true;  // names in a folder the sweep owns: never through a planted link
  ro.csv = dir / r.csv.filename();
  ro.summary = dir / (r.csv.stem().string() + ".summary.json");
  ro.progress = false;
  ro.force_budget = o.force_budget ? dir / (r.csv.stem().string() + ".budget.csv") : std::filesystem::path();
  if (!o.run.frames_dir.empty()) ro.frames_dir = o.run.frames_dir / r.csv.stem();
  std::ostringstream quiet;
  tbb::task_arena arena(threads);
  arena.execute([&] { r.result = run_scene(scene, ro, quiet); });
  RunOutput out{r.index,
                summary_row(r, o.axes.size(), o.force_budget),
                "",
                {{ro.csv.filename().string(), ""}, {ro.summary.filename().string(), ""}}};
  if (o.force_budget) out.files.push_back({ro.force_budget.filename().string(), ""});
  char note[256];
  std::snprintf(note, sizeof note, "%s: %s, %d frames, V/V0 %.3f", r.label.c_str(),
                std::string(run_status(r.result)).c_str(), r.result.frames_done,
                r.rest_volume > 0 ? r.result.measures.end[Measure::enclosed_volume] / r.rest_volume : 0.0);
  out.note = note;
  if (read_back) {
    const files::Folder scratch = files::Folder::user(dir);
    for (RunOutput::File& f : out.files) f.bytes = scratch.take(f.name);
  }
  return out;
}

// No run may write over what a run reads: a scene or mesh file that lies in --out under the name
// of a file the sweep writes there is refused before the first run (UsageError naming both).
void check_inputs_apart(const SweepOptions& o, const std::vector<SweepRun>& runs, const std::vector<Scene>& scenes) {
  std::set<std::string> written{summary_name(o.shard, o.shards)};
  for (const SweepRun& r : runs) {
    const std::string stem = r.csv.stem().string();
    written.insert({r.csv.filename().string(), stem + ".summary.json", stem + ".budget.csv"});
  }
  std::set<std::filesystem::path> seen;
  for (const Scene& s : scenes)
    for (const auto& [file, what] : scene_inputs(s))
      if (seen.insert(file).second && written.count(file.filename().string()) &&
          files::same_file(file.parent_path().empty() ? "." : file.parent_path(), o.out))
        throw UsageError("--out " + o.out.string() + ": the sweep writes " + file.filename().string() +
                         " there, which is " + what + " (" + file.string() + "); softlab never writes over its input");
}

}  // namespace

std::vector<SweepRun> run_sweep(const SweepOptions& o, std::ostream& log) {
  const MpiWorld& world = mpi_world();
  std::vector<Scene> scenes;
  std::vector<SweepRun> all = plan(o, scenes);  // on every rank: a bad value is refused before any run
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  const int per_rank = std::max(1, int(cores) / world.local_size);  // the ranks of a machine share its cores
  int jobs = o.jobs > 0 ? o.jobs : per_rank;
  const auto execute = [&](std::size_t k, const std::filesystem::path& dir, bool read_back) {
    return execute_run(o, all[k], scenes[k], dir, read_back, std::max(1, per_rank / jobs));
  };
  install_stop_handlers();
  const std::function<bool()> stop = [] { return stop_requested() != 0; };
  if (world.rank > 0) {  // another rank: runs what rank 0 hands out; rank 0 writes every file
    run_pool({}, jobs, o.out, execute, {}, stop, log);
    return {};
  }
  check_inputs_apart(o, all, scenes);
  const files::Folder folder = files::Folder::user(o.out);
  // A second sweep on this folder is refused; the shards of one sweep share it, one owner a shard.
  const files::FolderLock lock(
      folder, "sweep or merge",
      o.shards > 1 ? "shard-" + std::to_string(o.shard) + "-of-" + std::to_string(o.shards) : "");
  std::string header = "run";
  for (const SweepAxis& a : o.axes) header.append(",").append(a.key);
  header.append(",").append(sweep_summary_columns(o.force_budget));
  BudgetRollup budget(header);
  const CsvFile::Context context = summary_context(o, scenes, all.size());
  const std::string name = summary_name(o.shard, o.shards);
  const std::filesystem::path file = folder / name;
  const auto kept =
      o.resume ? complete_runs(o, folder, name, header, context, log) : std::map<std::size_t, std::string>{};
  CsvFile summary(files::Output::in(folder, name), header, context);  // the kept rows first, then each run as it ends
  std::vector<std::size_t> todo, mine;
  for (SweepRun& r : all) {
    if (r.index % o.shards != o.shard) continue;
    mine.push_back(r.index);
    if (const auto it = kept.find(r.index); it != kept.end())
      summary.row(it->second), r.kept = true;
    else
      todo.push_back(r.index);
  }
  if (world.size == 1) jobs = std::min(jobs, std::max(1, int(todo.size())));
  log << "sweep: " << todo.size() << " run(s) to do";
  if (o.shards > 1) log << " (shard " << o.shard << "/" << o.shards << " of " << all.size() << ")";
  if (!kept.empty()) log << ", " << kept.size() << " kept from the last sweep";
  log << " of '" << scenes.front().name << "', " << jobs << " at once" << (world.size > 1 ? " per rank on " : "")
      << (world.size > 1 ? std::to_string(world.size) + " ranks" : "") << ", " << std::max(1, per_rank / jobs)
      << " thread(s) each -> " << o.out.string() << "\n";

  const std::size_t status_column = 1 + o.axes.size();
  std::size_t done = 0;
  const auto begin = std::chrono::steady_clock::now();
  const RunFinished finished = [&](const RunOutput& out, int /*rank*/, const std::string& in_flight) {
    ++done;
    summary.row(out.row);
    const std::vector<std::string> fields = csv_fields(out.row);
    if (o.force_budget) budget.add(fields);
    const std::string status = fields[status_column];  // the rank that ran it knows the result
    all[out.run].result.failed = status == kBlewUp;
    if (status == kInterrupted && !all[out.run].result.interrupted_by) all[out.run].result.interrupted_by = 1;
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
    char line[480];
    std::snprintf(line, sizeof line, "sweep: %zu/%zu done, %.0f s elapsed, ETA %.0f s%s%s | %s\n", done, todo.size(),
                  elapsed, elapsed / double(done) * double(todo.size() - done),
                  in_flight.empty() ? "" : " | in flight ", in_flight.c_str(), out.note.c_str());
    log << line << std::flush;
  };
  run_pool(todo, jobs, o.out, execute, finished, stop, log);
  if (int sig = stop_requested())
    log << "sweep: stopped by signal " << sig << " after " << done << " of " << todo.size() << " run(s); "
        << file.filename().string() << " holds every run that ended (--resume " << o.out.string() << " finishes it)\n";
  budget.print(log);
  std::vector<SweepRun> runs;
  for (std::size_t k : mine) runs.push_back(std::move(all[k]));
  return runs;
}

}  // namespace softlab::lab
