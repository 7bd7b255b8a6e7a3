// SPDX-License-Identifier: MIT
// The sub-commands of `softlab`: one function per command declares its options on its CLI11
// sub-app and returns what runs it. The table in cli.cpp names each once, with its help line.
#pragma once

#include "solver/scene/scene.hpp"

#include <CLI/CLI.hpp>

#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace softlab::cli {

using Handler = std::function<int()>;

struct Command {
  std::string_view name;
  std::string_view doc;
  Handler (*add)(CLI::App& sub);
};

Handler add_list(CLI::App& sub);
Handler add_run(CLI::App& sub);
Handler add_neighbors(CLI::App& sub);
Handler add_sweep(CLI::App& sub);
Handler add_accuracy(CLI::App& sub);
Handler add_view(CLI::App& sub);

// The options that change a scene, as the --set assignments they stand for, in the order they
// apply: --preset NAME, then the shorthands (--backend, --integrator, --frames), then each --set.
// They are applied to the scene's text before it is validated, so every refusal reads alike.
struct SceneShorthands {
  std::string backend, integrator;
  int frames = -1;  // -1: not given
};
[[nodiscard]] std::vector<Override> overrides_of(const std::vector<std::string>& set, const std::string& preset,
                                                 const SceneShorthands& shorthands = {});

// The --threads option every command that computes takes.
void add_threads_option(CLI::App& sub, int& threads);
// --precision float|double.
void add_precision_option(CLI::App& sub, std::string& precision);
// --limit NAME=N (repeatable): raises or lowers one of the limits of core/limits.hpp.
void add_limit_option(CLI::App& sub);

// The whole program: parses argv, runs the sub-command, returns the exit status (cli.cpp).
int run_cli(int argc, char** argv);

}  // namespace softlab::cli
