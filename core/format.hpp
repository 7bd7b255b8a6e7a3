// SPDX-License-Identifier: MIT
// Numbers as text, one way through the project: the shortest of %g at a number of significant
// digits ("0.001", "1e+09"), or a fixed number of decimals. Messages show a value that is not
// finite as nan or inf; a CSV cell never holds one (the runs stop first, run/frame_table.hpp), and
// the CSV forms write it as an empty cell should one reach them.
#pragma once

#include <string>

namespace softlab {

[[nodiscard]] std::string format_number(double v, int digits = 6);  // messages: "1e+09", "nan"
[[nodiscard]] std::string csv_number(double v, int digits = 6);     // a CSV cell: "" when not finite
[[nodiscard]] std::string csv_fixed(double v, int decimals);        // a CSV cell: "%.Nf"

}  // namespace softlab
