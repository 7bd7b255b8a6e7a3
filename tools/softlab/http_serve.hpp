// SPDX-License-Identifier: MIT
// A static file server for `softlab view --serve`: GET and HEAD of the files under one folder,
// on 127.0.0.1 only, until SIGINT or SIGTERM.
//
// Every request is resolved to weakly_canonical(root / path) and served only when that lies under
// canonical(root): "..", its encodings and links out of the folder are all refused (404), and no
// call on a request's path throws. Many clients are served at once by one poll loop (at most
// kMaxClients; more get 503), each bounded in time (its request must arrive within
// kRequestSeconds, and a reply that makes no progress for kStallSeconds is dropped) and size (a
// request line and headers of at most kMaxRequestBytes), so no client can hold another. A bad
// request is answered with its status and logged on stderr; it never ends the server.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace softlab::cli {

inline constexpr int kMaxClients = 64;
inline constexpr double kRequestSeconds = 5;
inline constexpr double kStallSeconds = 10;
inline constexpr std::size_t kMaxRequestBytes = 16384;

// What a request target (the path of "GET /path HTTP/1.1") names under `root` (canonical).
struct Resolved {
  int status = 404;            // 200, 400, 404 or 414
  std::filesystem::path file;  // when 200: a regular file under root
  std::string why;             // for the log when not 200
};
[[nodiscard]] Resolved resolve_request(const std::filesystem::path& root, std::string_view target);

// Binds 127.0.0.1:port (0: any free port), prints the URL to stdout, serves until a stop signal.
// Returns 0 when stopped; throws IoError when the port cannot be bound.
int serve_folder(const std::filesystem::path& root, int port);

}  // namespace softlab::cli
