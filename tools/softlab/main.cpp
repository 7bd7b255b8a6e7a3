// SPDX-License-Identifier: MIT
// softlab: the command line of cli.cpp, with softlab's own tables.
#include "commands.hpp"

int main(int argc, char** argv) { return softlab::cli::run_cli(argc, argv); }
