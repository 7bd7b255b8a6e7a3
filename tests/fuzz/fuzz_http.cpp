// SPDX-License-Identifier: MIT
// Fuzz target: the path of an HTTP request to `softlab view --serve`. Any bytes as the request
// target must give a status, never a crash, a throw, a hang or a sanitizer report; and when the
// status is 200 the file lies under the served folder (links resolved), never outside it.
#include "http_serve.hpp"

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string_view>

namespace {

namespace fs = std::filesystem;

// A served folder with files, a sub-folder, a link inside and links out of it; a secret beside it.
fs::path root() {
  static const fs::path dir = [] {
    const fs::path base = fs::temp_directory_path() / ("softlab-fuzz-http-" + std::to_string(::getpid()));
    fs::create_directories(base / "root/lib");
    std::ofstream(base / "root/index.html") << "page";
    std::ofstream(base / "root/lib/viewer.js") << "js";
    std::ofstream(base / "secret.txt") << "secret";
    std::error_code ec;
    fs::create_symlink(base / "secret.txt", base / "root/out.txt", ec);
    fs::create_directory_symlink(base, base / "root/up", ec);
    fs::create_symlink("index.html", base / "root/in.html", ec);
    fs::create_symlink("loop", base / "root/loop", ec);
    return fs::canonical(base / "root");
  }();
  return dir;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const fs::path r = root();
  const auto got = softlab::cli::resolve_request(r, std::string_view(reinterpret_cast<const char*>(data), size));
  if (got.status == 200) {
    std::error_code ec;
    const fs::path real = fs::canonical(got.file, ec);
    const auto [end, rest] = std::mismatch(r.begin(), r.end(), real.begin(), real.end());
    if (ec || end != r.end() || !fs::is_regular_file(real)) std::abort();  // served outside the folder
  }
  return 0;
}
