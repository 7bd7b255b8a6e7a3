// A static file server for `softlab view --serve`: GET and HEAD of the files under one folder,
// on 127.0.0.1 only, one connection at a time, until SIGINT or SIGTERM. Paths with ".." or that
// leave the folder get 404; a folder's path serves its index.html.
#pragma once

#include <filesystem>

namespace softlab::cli {

// Binds 127.0.0.1:port (0: any free port), prints the URL to stdout, serves until a stop signal.
// Returns 0 when stopped; throws IoError when the port cannot be bound.
int serve_folder(const std::filesystem::path& root, int port);

}  // namespace softlab::cli
