// SPDX-License-Identifier: MIT
// What this softlab was built as: its version, the commit it was configured at, the compiler,
// the flags and the instruction set its kernels use. `softlab --version` prints it, every run
// summary records it, and the benchmark binary puts it in its context.
#pragma once

#include <string>
#include <string_view>

namespace softlab::inline run {

struct BuildInfo {
  std::string_view version;     // the project's version (CMakeLists.txt)
  std::string_view commit;      // git's short hash at configure time, "unknown" outside a checkout
  std::string_view compiler;    // the compiler's own version string
  std::string_view cxx_flags;   // the build type's flags, and -march=native when native
  std::string_view kernel_isa;  // the SIMD kernels' instruction set: avx512 or scalar
};

[[nodiscard]] const BuildInfo& build_info();

// "softlab 0.1.0 (commit ...)" and one "name: value" line per field, for --version.
[[nodiscard]] std::string build_description();

}  // namespace softlab::run
