// SPDX-License-Identifier: MIT
// A run's status file (CSV_STEM.summary.json), written with nlohmann-json and renamed into
// place, so a reader never sees half of one.
#pragma once

#include "core/files.hpp"
#include "run/runner.hpp"

#include <filesystem>
#include <string_view>

namespace softlab::inline run {

void write_run_summary(const files::Output& file, const Scene& scene, const RunResult& r, std::string_view status);

}  // namespace softlab::run
