// SPDX-License-Identifier: MIT
// softlab view: the browser page of a run's frames or a sweep's output (view_page.hpp), and
// --serve PORT to look at it from another machine.
#include "commands.hpp"
#include "core/types.hpp"
#include "http_serve.hpp"
#include "view_page.hpp"

#include <cstdio>
#include <memory>

namespace softlab::cli {

namespace {

struct ViewArgs {
  std::string dir;
  int port = -1;
};

int view_command(const ViewArgs& a) {
  const std::filesystem::path dir = a.dir;
  if (!std::filesystem::is_directory(dir)) throw InputError(a.dir + ": not a folder");
  const std::filesystem::path assets = view_assets();
  if (std::filesystem::is_regular_file(dir / "run.json")) {
    const PageInfo p = write_run_page(dir, assets, dir);
    std::printf("page: %s (%zu frames, data %.1f MB)\n", p.page.string().c_str(), p.frames, double(p.data_bytes) / 1e6);
  } else {
    const PageInfo p = write_sweep_page(dir, assets);
    std::printf("page: %s (%zu runs, %zu with frames)\n", p.page.string().c_str(), p.frames, p.linked);
  }
  std::fflush(stdout);
  return a.port >= 0 ? serve_folder(dir, a.port) : 0;
}

}  // namespace

Handler add_view(CLI::App& sub) {
  auto a = std::make_shared<ViewArgs>();
  sub.add_option("dir", a->dir, "A run's frames folder (--frames-out DIR --format vtp) or a sweep's --out folder")
      ->required();
  sub.add_option("--serve", a->port, "Serve the folder on 127.0.0.1:PORT until Ctrl-C (0: any free port)")
      ->check(CLI::Range(0, 65535));
  add_limit_option(sub);
  return [a] { return view_command(*a); };
}

}  // namespace softlab::cli
