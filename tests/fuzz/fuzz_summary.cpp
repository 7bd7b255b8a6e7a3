// SPDX-License-Identifier: MIT
// Fuzz target: a sweep's summary as --resume and --merge read it back. Any bytes must give a
// summary or an InputError; the rows it keeps split into fields, and comparing it with a sweep's
// identity names a difference or none. Never a crash, a hang or a sanitizer report.
#include "core/errors.hpp"
#include "lab/sweep_files.hpp"

#include <cstddef>
#include <cstdint>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace softlab;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const lab::SummaryFile s = lab::parse_summary(text, "fuzz/summary.csv");
    for (const lab::SummaryRow& r : s.rows) (void)lab::csv_fields(r.text);
    (void)lab::sweep_difference(s, "run,alpha,status", {"# study: sweep", "# runs: 2"});
  } catch (const InputError&) {
  }
  return 0;
}
