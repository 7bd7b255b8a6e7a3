#include "http_serve.hpp"

#include "neighbors/types.hpp"
#include "run/stop_signal.hpp"
#include "solver/mesh/mesh_io.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

namespace softlab::cli {

namespace fs = std::filesystem;

namespace {

std::string_view content_type(const fs::path& p) {
  const std::string ext = p.extension().string();
  if (ext == ".html") return "text/html; charset=utf-8";
  if (ext == ".js") return "text/javascript; charset=utf-8";
  if (ext == ".css") return "text/css; charset=utf-8";
  if (ext == ".json") return "application/json";
  if (ext == ".csv") return "text/csv; charset=utf-8";
  if (ext == ".png") return "image/png";
  return "application/octet-stream";
}

// The request path decoded (%XX), without its query; empty when it is not a plain absolute path.
std::string decoded_path(std::string_view target) {
  target = target.substr(0, target.find_first_of("?#"));
  std::string out;
  for (std::size_t i = 0; i < target.size(); ++i) {
    if (target[i] == '%') {
      const std::string hex(target.substr(i + 1, 2));
      char* end = nullptr;
      const long c = std::strtol(hex.c_str(), &end, 16);
      if (hex.size() != 2 || end != hex.c_str() + 2) return {};
      out += static_cast<char>(c);
      i += 2;
    } else {
      out += target[i];
    }
  }
  if (out.empty() || out[0] != '/' || out.find('\0') != std::string::npos) return {};
  return out;
}

void send_all(int fd, std::string_view data) {
  while (!data.empty()) {
    const ssize_t n = ::send(fd, data.data(), data.size(), MSG_NOSIGNAL);
    if (n <= 0) return;  // the client went away
    data.remove_prefix(static_cast<std::size_t>(n));
  }
}

void answer(int fd, const fs::path& root) {
  std::string request;
  char buf[4096];
  while (request.find("\r\n\r\n") == std::string::npos && request.size() < 65536) {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, 2000) <= 0) return;
    const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
    if (n <= 0) return;
    request.append(buf, static_cast<std::size_t>(n));
  }
  const std::size_t sp1 = request.find(' '), sp2 = request.find(' ', sp1 + 1);
  const std::string method = request.substr(0, sp1);
  const std::string path = sp2 == std::string::npos ? "" : decoded_path(request.substr(sp1 + 1, sp2 - sp1 - 1));
  const auto reply = [&](const char* status, std::string_view type, std::string_view body) {
    std::string head = "HTTP/1.1 ";
    head.append(status).append("\r\nContent-Type: ").append(type).append("\r\nContent-Length: ");
    head.append(std::to_string(body.size())).append("\r\nConnection: close\r\n\r\n");
    send_all(fd, head);
    if (method != "HEAD") send_all(fd, body);
  };
  if (method != "GET" && method != "HEAD") return reply("405 Method Not Allowed", "text/plain", "GET or HEAD\n");
  fs::path file = root / fs::path(path).relative_path();
  const bool escapes = path.empty() || fs::path(path).lexically_normal().string().find("..") != std::string::npos;
  if (!escapes && fs::is_directory(file)) file /= "index.html";
  if (escapes || !fs::is_regular_file(file)) return reply("404 Not Found", "text/plain", "not found\n");
  try {
    reply("200 OK", content_type(file), read_file_bytes(file));
  } catch (const std::exception&) {
    reply("500 Internal Server Error", "text/plain", "cannot read\n");
  }
}

}  // namespace

int serve_folder(const fs::path& root, int port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) throw IoError(std::string("--serve: no socket: ") + std::strerror(errno));
  const int yes = 1;
  ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<std::uint16_t>(port));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t len = sizeof addr;
  if (::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0 || ::listen(fd, 16) != 0 ||
      ::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len) != 0) {
    const std::string why = std::strerror(errno);
    ::close(fd);
    throw IoError("--serve " + std::to_string(port) + ": cannot listen on 127.0.0.1 (" + why + ")");
  }
  install_stop_handlers();
  std::printf("serving %s at http://127.0.0.1:%d/ (Ctrl-C stops)\n", root.string().c_str(), ntohs(addr.sin_port));
  std::fflush(stdout);
  while (!stop_requested()) {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, 200) <= 0) continue;  // wakes to see a stop signal
    const int client = ::accept4(fd, nullptr, nullptr, SOCK_CLOEXEC);
    if (client < 0) continue;
    answer(client, root);
    ::close(client);
  }
  ::close(fd);
  std::printf("softlab view: stopped serving\n");
  return 0;
}

}  // namespace softlab::cli
