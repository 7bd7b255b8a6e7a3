// SPDX-License-Identifier: MIT
// softlab — the command-line front end. Each sub-command is one function (its own file here)
// and one line of the table below. run_cli is the whole program, for softlab's main.cpp and for
// the main softlab_add_lab writes a project's own lab (cmake/softlabLab.cmake).
#include "commands.hpp"
#include "core/exit_status.hpp"
#include "core/limits.hpp"
#include "run/build_info.hpp"

#include <array>
#include <csignal>
#include <cstdio>

namespace softlab::cli {

namespace {

constexpr auto kCommands = std::to_array<Command>({
    {"list", "List built-in scenes, presets, integrators, backends, generators, studies; --keys: every scene key",
     add_list},
    {"run", "Run a scene and write a per-frame CSV", add_run},
    {"sweep", "Run a scene over the Cartesian product of --set values, in parallel; one CSV per run and summary.csv",
     add_sweep},
    {"accuracy",
     "The accuracy lab: error against cost, stability against stiffness, energy drift, float against "
     "double, the seed's variants (CSV files)",
     add_accuracy},
    {"neighbors", "Find all point pairs within a radius in your own point set, with one or every backend",
     add_neighbors},
    {"view", "Write a browser page of a run's VTK frames or a sweep's output (works from file://); --serve PORT",
     add_view},
});

}  // namespace

std::vector<Override> overrides_of(const std::vector<std::string>& set, const std::string& preset,
                                   const SceneShorthands& shorthands) {
  std::vector<Override> out;
  if (!preset.empty()) out.push_back({"preset", preset});
  if (!shorthands.backend.empty()) out.push_back({"backend", shorthands.backend});
  if (!shorthands.integrator.empty()) out.push_back({"integrator", shorthands.integrator});
  if (shorthands.frames >= 0) out.push_back({"frames", std::to_string(shorthands.frames)});
  for (const std::string& s : set) out.push_back(parse_override(s));
  return out;
}

void add_threads_option(CLI::App& sub, int& threads) {
  sub.add_option("--threads", threads, "Worker threads (0 = all cores)")->check(CLI::NonNegativeNumber);
}

void add_limit_option(CLI::App& sub) {
  std::string names;
  for (const Limit& l : limits())
    names += "\n    " + std::string(l.name) + " (" + std::to_string(static_cast<long long>(l.value)) +
             "): " + std::string(l.doc);
  sub.add_option_function<std::vector<std::string>>(
         "--limit",
         [](const std::vector<std::string>& v) {
           for (const std::string& s : v) set_limit(s);
         },
         "NAME=N: a limit checked before allocating (repeatable):" + names)
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
}

void add_precision_option(CLI::App& sub, std::string& precision) {
  sub.add_option("--precision", precision, "Floating-point type of the solver")
      ->capture_default_str()
      ->check(CLI::IsMember({"float", "double"}));
}

int run_cli(int argc, char** argv) {
  CLI::App app{
      "softlab — a performance lab for the general soft body model.\n"
      "Exit status: 0 ok, 1 bad input (a file, a scene field, a limit), 2 bad usage (an option,\n"
      "or an output that is also an input), 3 the simulation blew up (a sweep: a run did),\n"
      "4 a backend disagreed with brute (neighbors --backend all), 5 a file could not be\n"
      "written (disk full, unwritable folder, a device or link as target), 128+N stopped by\n"
      "signal N (Ctrl-C: 130, SIGTERM: 143, SIGHUP: 129, SIGPIPE: 141) after a whole frame,\n"
      "70 a bug in softlab (a broken internal invariant: please report it)."};
  app.require_subcommand(1);
  app.set_version_flag("--version", build_description(), "Print the version, commit, compiler, flags and kernel ISA");
  std::signal(SIGXFSZ, SIG_IGN);  // a file-size limit is a failed write (exit 5), not a core dump
  std::vector<std::pair<CLI::App*, Handler>> handlers;
  for (const Command& c : kCommands) {
    CLI::App* sub = app.add_subcommand(std::string(c.name), std::string(c.doc));
    handlers.emplace_back(sub, c.add(*sub));
  }
  try {
    try {
      app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
      return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
      return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
      return app.exit(e);
    } catch (const CLI::ParseError& e) {
      (void)app.exit(e);  // prints CLI11's message and the hint to --help
      return 2;
    }
    for (auto& [sub, run] : handlers)
      if (*sub) return run();
  } catch (...) {
    return report_current_exception("softlab");
  }
  return 0;
}

}  // namespace softlab::cli
