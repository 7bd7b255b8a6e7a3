// SPDX-License-Identifier: MIT
// Fuzz target: `softlab view` on a frames folder whose run.json (and so every name it gives) is
// hostile. The folder holds one real frame, its series, a CSV beside it and a secret outside it;
// each input becomes run.json and the page is packed. Any bytes must give a page or an
// InputError, never a crash, a hang or a sanitizer report, and no page may hold the secret.
#include "core/errors.hpp"
#include "view_page.hpp"

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

namespace {

namespace fs = std::filesystem;

void put(const fs::path& p, std::string_view bytes) {
  std::ofstream(p, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// A frames folder like softlab writes, made once per process from the seed frame.
fs::path folder() {
  static const fs::path dir = [] {
    const fs::path base = fs::temp_directory_path() / ("softlab-fuzz-run-json-" + std::to_string(::getpid()));
    fs::create_directories(base / "frames");
    const char* seed = std::getenv("SOFTLAB_FUZZ_SEED_VTP");
    fs::copy_file(seed ? seed : "tests/fuzz/seeds/icosahedron.vtp", base / "frames/frame_000000_body0.vtp",
                  fs::copy_options::overwrite_existing);
    put(base / "frames/run.pvd",
        "<VTKFile type=\"Collection\"><Collection><DataSet timestep=\"0\" part=\"0\" "
        "file=\"frame_000000_body0.vtp\"/></Collection></VTKFile>\n");
    put(base / "frames/run.csv", "frame,time\n0,0\n");
    put(base / "secret.csv", "SOFTLAB-SECRET,x\n1,2\n");
    return base / "frames";
  }();
  return dir;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const fs::path dir = folder();
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  put(dir / "run.json", input);
  // The page may echo what run.json says (its description, a body's name), and libFuzzer learns
  // the marker from the comparison below; so the marker proves a read outside the folder only
  // when the input itself does not hold it.
  constexpr std::string_view kSecret = "SOFTLAB-SECRET";
  const bool input_names_secret = input.find(kSecret) != std::string_view::npos;
  try {
    std::size_t frames = 0;
    const std::string js = softlab::cli::pack_run(dir, dir, frames);
    if (!input_names_secret && js.find(kSecret) != std::string::npos) std::abort();  // read outside the folder
  } catch (const softlab::InputError&) {
  }
  return 0;
}
