// SPDX-License-Identifier: MIT
#include "run/build_info.hpp"

#include "neighbors/distance_kernels.hpp"

// Set for this file alone by run/CMakeLists.txt, so a new commit recompiles nothing else.
#ifndef SOFTLAB_VERSION
#define SOFTLAB_VERSION "unknown"
#endif
#ifndef SOFTLAB_GIT_SHA
#define SOFTLAB_GIT_SHA "unknown"
#endif
#ifndef SOFTLAB_CXX_FLAGS
#define SOFTLAB_CXX_FLAGS ""
#endif

namespace softlab::inline run {

const BuildInfo& build_info() {
  static const BuildInfo info{SOFTLAB_VERSION, SOFTLAB_GIT_SHA, __VERSION__, SOFTLAB_CXX_FLAGS, neighbors::kKernelIsa};
  return info;
}

std::string build_description() {
  const BuildInfo& b = build_info();
  std::string out = "softlab " + std::string(b.version) + "\n";
  out += "commit: " + std::string(b.commit) + "\n";
  out += "compiler: " + std::string(b.compiler) + "\n";
  out += "cxx_flags: " + std::string(b.cxx_flags) + "\n";
  out += "kernel_isa: " + std::string(b.kernel_isa);
  return out;
}

}  // namespace softlab::run
