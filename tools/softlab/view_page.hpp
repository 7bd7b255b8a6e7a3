// SPDX-License-Identifier: MIT
// `softlab view`: a self-contained page beside a run's VTK frames (run/vtk_frames.hpp) or a
// sweep's summary.csv, that works from file:// with no network.
//
//   DIR/index.html      the viewer (tools/view/index.html)
//   DIR/lib/            three.js and uPlot from the npm packages the set-up installs
//                       (tools/view/node_modules, or $SOFTLAB_VIEW_DIR/node_modules), their
//                       licences, and the viewer's own viewer.js and viewer.css
//   DIR/data/run.js     the run: window.SOFTLAB_RUN = {meta, frames, bodies, colliders, csv};
//                       positions and per-point arrays as base64 of little-endian float32 (a
//                       vector array as its length, "|velocity|"), contact as uint8
//
// A sweep's folder gets an index.html of its summary.csv, each run linked to the page written
// in its frames folder (any folder below DIR with a run.json whose CSV is that run's).
#pragma once

#include <cstddef>
#include <filesystem>

namespace softlab::cli {

struct PageInfo {
  std::filesystem::path page;
  std::size_t frames = 0;         // run: frames packed; sweep: runs listed
  std::size_t linked = 0;         // sweep: runs with a page
  std::uintmax_t data_bytes = 0;  // run: size of data/run.js
};

// The viewer's files (core/data_dir.hpp: $SOFTLAB_VIEW_DIR, the installed share/softlab/view or tools/view).
[[nodiscard]] std::filesystem::path view_assets();

// Throws InputError naming the file at fault (a missing run.json, a cut-short frame, a file it
// names outside the folder, ...). Every name run.json and run.pvd give is a file of the frames
// folder, read without following links; the CSV lies inside `root` (the folder `softlab view`
// shows: the frames folder, or the sweep's) or is a softlab frame CSV. Frames past the page
// limits (page_frames, page_bytes) are thinned to every k-th, with a message that says so.
PageInfo write_run_page(const std::filesystem::path& frames_dir, const std::filesystem::path& assets,
                        const std::filesystem::path& root);
// What write_run_page puts in data/run.js, and how many frames (the fuzzer's entry: it reads the
// folder and writes nothing).
[[nodiscard]] std::string pack_run(const std::filesystem::path& frames_dir, const std::filesystem::path& root,
                                   std::size_t& frames_packed);
PageInfo write_sweep_page(const std::filesystem::path& sweep_dir, const std::filesystem::path& assets);

}  // namespace softlab::cli
