// softlab — the command-line front end. Each sub-command is one function (its own file here)
// and one line of the table below.
#include "commands.hpp"
#include "solver/simulation_error.hpp"

#include <array>
#include <cstdio>
#include <filesystem>

namespace softlab::cli {

namespace {

constexpr std::array<Command, 6> kCommands{{
    {"list", "List built-in scenes, presets, integrators, backends, generators, studies; --keys: every scene key", add_list},
    {"run", "Run a scene and write a per-frame CSV", add_run},
    {"sweep", "Run a scene over the Cartesian product of --set values, in parallel; one CSV per run and summary.csv",
     add_sweep},
    {"accuracy", "The accuracy lab: error against cost, stability against stiffness, energy drift, float against "
                 "double, the seed's variants (CSV files)", add_accuracy},
    {"neighbors", "Find all point pairs within a radius in your own point set, with one or every backend",
     add_neighbors},
    {"view", "Write a browser page of a run's VTK frames or a sweep's output (works from file://); --serve PORT",
     add_view},
}};

}  // namespace

std::vector<Override> overrides_of(const std::vector<std::string>& set, const std::string& preset) {
  std::vector<Override> out;
  if (!preset.empty()) out.push_back({"preset", preset});
  for (const std::string& s : set) out.push_back(parse_override(s));
  return out;
}

void add_threads_option(CLI::App& sub, int& threads) {
  sub.add_option("--threads", threads, "Worker threads (0 = all cores)")->check(CLI::NonNegativeNumber);
}

void add_precision_option(CLI::App& sub, std::string& precision) {
  sub.add_option("--precision", precision, "Floating-point type of the solver")
      ->capture_default_str()->check(CLI::IsMember({"float", "double"}));
}

}  // namespace softlab::cli

int main(int argc, char** argv) {
  using namespace softlab;
  CLI::App app{"softlab — a performance lab for the general soft body model.\n"
               "Exit status: 0 ok, 1 bad input, 2 bad usage, 3 the simulation blew up,\n"
               "4 a backend disagreed with brute (neighbors --backend all), 5 a file could not be\n"
               "written (disk full, unwritable folder), 128+N stopped by signal N (Ctrl-C: 130,\n"
               "SIGTERM: 143) after a whole frame."};
  app.require_subcommand(1);
  std::vector<std::pair<CLI::App*, cli::Handler>> handlers;
  for (const cli::Command& c : cli::kCommands) {
    CLI::App* sub = app.add_subcommand(std::string(c.name), std::string(c.doc));
    handlers.emplace_back(sub, c.add(*sub));
  }
  CLI11_PARSE(app, argc, argv);
  try {
    for (auto& [sub, run] : handlers)
      if (*sub) return run();
  } catch (const InputError& e) {
    std::fprintf(stderr, "softlab: error: %s\n", e.what());
    return 1;
  } catch (const SimulationError& e) {
    std::fprintf(stderr, "softlab: simulation stopped: %s\n", e.what());
    return 3;
  } catch (const IoError& e) {
    std::fprintf(stderr, "softlab: I/O error: %s\n", e.what());
    return 5;
  } catch (const std::filesystem::filesystem_error& e) {
    std::fprintf(stderr, "softlab: I/O error: %s\n", e.what());
    return 5;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "softlab: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
