// SPDX-License-Identifier: MIT
#include "http_serve.hpp"

#include "core/errors.hpp"
#include "run/stop_signal.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <list>
#include <string>
#include <vector>

namespace softlab::cli {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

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

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

// Whether `p` is `base` or lies below it, component by component.
bool under(const fs::path& base, const fs::path& p) {
  auto b = base.begin(), q = p.begin();
  for (; b != base.end(); ++b, ++q)
    if (q == p.end() || *b != *q) return false;
  return true;
}

const char* reason(int status) {
  switch (status) {
    case 200:
      return "OK";
    case 400:
      return "Bad Request";
    case 404:
      return "Not Found";
    case 405:
      return "Method Not Allowed";
    case 408:
      return "Request Timeout";
    case 414:
      return "URI Too Long";
    case 431:
      return "Request Header Fields Too Large";
    case 503:
      return "Service Unavailable";
    default:
      return "Internal Server Error";
  }
}

std::string head(int status, std::string_view type, std::uintmax_t length) {
  std::string h = "HTTP/1.1 " + std::to_string(status) + " " + reason(status) + "\r\nContent-Type: ";
  h.append(type).append("\r\nContent-Length: ").append(std::to_string(length));
  h.append("\r\nX-Content-Type-Options: nosniff\r\nConnection: close\r\n\r\n");
  return h;
}

// One client: its request as it arrives, then the reply (head and small bodies in `out`, a
// file's bytes read from `file` as the client takes them).
struct Client {
  int fd = -1;
  std::string peer;
  Clock::time_point since, progress;
  std::string in, out;
  std::size_t sent = 0;
  int file = -1;
  std::uintmax_t file_left = 0;
  bool replying = false;
  ~Client() {
    if (file >= 0) ::close(file);
    if (fd >= 0) ::close(fd);
  }
};

void log_request(const Client& c, std::string_view line, int status, std::string_view why) {
  std::string shown(line.substr(0, 200));
  for (char& ch : shown)
    if (static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f) ch = '?';
  std::fprintf(stderr, "softlab view: %s \"%s\" %d%s%s\n", c.peer.c_str(), shown.c_str(), status,
               why.empty() ? "" : ": ", std::string(why).c_str());
}

void reply_text(Client& c, int status, std::string_view method, std::string_view body) {
  c.out = head(status, "text/plain; charset=utf-8", body.size());
  if (method != "HEAD") c.out.append(body);
  c.replying = true;
  c.progress = Clock::now();
}

// The request is whole in c.in: parse its first line and choose the reply.
void answer(Client& c, const fs::path& root) {
  const std::string line = c.in.substr(0, c.in.find("\r\n"));
  const std::size_t sp1 = line.find(' '), sp2 = line.find(' ', sp1 == std::string::npos ? sp1 : sp1 + 1);
  if (sp1 == std::string::npos || sp2 == std::string::npos || line.compare(sp2 + 1, 5, "HTTP/") != 0) {
    log_request(c, line, 400, "not an HTTP request line");
    return reply_text(c, 400, "GET", "bad request\n");
  }
  const std::string method = line.substr(0, sp1);
  if (method != "GET" && method != "HEAD") {
    log_request(c, line, 405, "");
    return reply_text(c, 405, method, "GET or HEAD\n");
  }
  const Resolved r = resolve_request(root, std::string_view(line).substr(sp1 + 1, sp2 - sp1 - 1));
  int fd = -1;
  struct stat st {};
  if (r.status == 200) {
    fd = ::open(r.file.c_str(), O_RDONLY | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
    if (fd >= 0 && (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode))) ::close(fd), fd = -1;
  }
  if (fd < 0) {
    const int status = r.status == 200 ? 404 : r.status;
    log_request(c, line, status, r.status == 200 ? "cannot be opened" : r.why);
    return reply_text(c, status, method, status == 404 ? "not found\n" : "bad request\n");
  }
  c.out = head(200, content_type(r.file), static_cast<std::uintmax_t>(st.st_size));
  if (method == "HEAD") {
    ::close(fd);
  } else {
    c.file = fd;
    c.file_left = static_cast<std::uintmax_t>(st.st_size);
  }
  c.replying = true;
  c.progress = Clock::now();
}

// Reads what the client sent; answers once the head is whole. False: drop the client.
bool on_readable(Client& c, const fs::path& root) {
  char buf[4096];
  const ssize_t n = ::recv(c.fd, buf, sizeof buf, 0);
  if (n == 0 || (n < 0 && errno != EAGAIN && errno != EINTR)) return false;
  if (n < 0 || c.replying) return true;  // bytes after the head are not read
  c.in.append(buf, static_cast<std::size_t>(n));
  const std::size_t end = std::min(c.in.find("\r\n\r\n"), c.in.find("\n\n"));
  if (end == std::string::npos ? c.in.size() <= kMaxRequestBytes : end <= kMaxRequestBytes) {
    if (end != std::string::npos) answer(c, root);
  } else {
    log_request(c, c.in.substr(0, c.in.find('\r')), 431,
                "request head over " + std::to_string(kMaxRequestBytes) + " bytes");
    reply_text(c, 431, "GET", "request too large\n");
  }
  return true;
}

// Sends what the client will take. False: the reply is done or the client went away.
bool on_writable(Client& c) {
  while (true) {
    if (c.sent == c.out.size()) {
      c.out.clear();
      c.sent = 0;
      if (c.file < 0 || c.file_left == 0) return false;
      c.out.resize(static_cast<std::size_t>(std::min<std::uintmax_t>(c.file_left, 65536)));
      const ssize_t got = ::read(c.file, c.out.data(), c.out.size());
      if (got <= 0) return false;  // the file shrank: the client sees a short body and the close
      c.out.resize(static_cast<std::size_t>(got));
      c.file_left -= static_cast<std::uintmax_t>(got);
    }
    const ssize_t n = ::send(c.fd, c.out.data() + c.sent, c.out.size() - c.sent, MSG_NOSIGNAL | MSG_DONTWAIT);
    if (n < 0) return errno == EAGAIN || errno == EINTR;
    c.sent += static_cast<std::size_t>(n);
    c.progress = Clock::now();
  }
}

double seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

}  // namespace

Resolved resolve_request(const fs::path& root, std::string_view target) {
  if (target.size() > 4096) return {414, {}, "request path over 4096 bytes"};
  target = target.substr(0, target.find_first_of("?#"));
  std::string path;
  for (std::size_t i = 0; i < target.size(); ++i) {
    if (target[i] != '%') {
      path += target[i];
      continue;
    }
    const int hi = i + 2 < target.size() ? hex_digit(target[i + 1]) : -1, lo = hi >= 0 ? hex_digit(target[i + 2]) : -1;
    if (lo < 0) return {400, {}, "a bad %-escape"};
    path += static_cast<char>(hi * 16 + lo);
    i += 2;
  }
  if (path.empty() || path[0] != '/') return {400, {}, "not an absolute path"};
  if (path.find('\0') != std::string::npos) return {400, {}, "a NUL byte in the path"};
  fs::path rel;
  for (std::size_t start = 1; start <= path.size();) {
    std::size_t end = path.find('/', start);
    if (end == std::string::npos) end = path.size();
    const std::string part = path.substr(start, end - start);
    if (part == "..") return {404, {}, "outside the folder ('..')"};
    if (part.size() > 255) return {404, {}, "a name over 255 bytes"};
    if (!part.empty() && part != ".") rel /= part;
    start = end + 1;
  }
  std::error_code ec;
  fs::path p = fs::weakly_canonical(root / rel, ec);  // links resolved; never throws
  if (ec) return {404, {}, "cannot be resolved (" + ec.message() + ")"};
  if (!under(root, p)) return {404, {}, "outside the folder (through a link)"};
  auto st = fs::status(p, ec);
  if (!ec && fs::is_directory(st)) {
    p = fs::weakly_canonical(p / "index.html", ec);
    if (ec || !under(root, p)) return {404, {}, "no index.html in the folder"};
    st = fs::status(p, ec);
  }
  if (ec || !fs::is_regular_file(st)) return {404, {}, "no such file"};
  return {200, p, {}};
}

// long: the server's one loop — accept, read, answer, write and time out, each client in turn
int serve_folder(const fs::path& folder, int port) {
  std::error_code ec;
  const fs::path root = fs::canonical(folder, ec);
  if (ec) throw InputError(folder.string() + ": cannot be served (" + ec.message() + ")");
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  if (fd < 0) throw IoError(std::string("--serve: no socket: ") + std::strerror(errno));
  const int yes = 1;
  ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<std::uint16_t>(port));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t len = sizeof addr;
  if (::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0 || ::listen(fd, 128) != 0 ||
      ::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len) != 0) {
    const std::string why = std::strerror(errno);
    ::close(fd);
    throw IoError("--serve " + std::to_string(port) + ": cannot listen on 127.0.0.1 (" + why + ")");
  }
  install_stop_handlers();
  std::printf("serving %s at http://127.0.0.1:%d/ (Ctrl-C stops)\n", root.string().c_str(), ntohs(addr.sin_port));
  std::fflush(stdout);
  std::list<Client> clients;
  std::vector<pollfd> polls;
  while (!stop_requested()) {
    polls.assign(1, pollfd{fd, POLLIN, 0});
    for (const Client& c : clients) polls.push_back({c.fd, static_cast<short>(c.replying ? POLLOUT : POLLIN), 0});
    if (::poll(polls.data(), polls.size(), 200) < 0 && errno != EINTR) break;
    const auto now = Clock::now();
    if (polls[0].revents & POLLIN) {
      for (int k = 0; k < 16; ++k) {  // a few at a time, so a flood cannot starve the others
        sockaddr_in peer{};
        socklen_t plen = sizeof peer;
        const int cfd = ::accept4(fd, reinterpret_cast<sockaddr*>(&peer), &plen, SOCK_CLOEXEC | SOCK_NONBLOCK);
        if (cfd < 0) break;
        Client& c = clients.emplace_back();
        c.fd = cfd;
        char ip[INET_ADDRSTRLEN] = "?";
        ::inet_ntop(AF_INET, &peer.sin_addr, ip, sizeof ip);
        c.peer = std::string(ip) + ":" + std::to_string(ntohs(peer.sin_port));
        c.since = c.progress = now;
        if (clients.size() > static_cast<std::size_t>(kMaxClients)) {
          log_request(c, "", 503, "more than " + std::to_string(kMaxClients) + " clients at once");
          reply_text(c, 503, "GET", "busy\n");
        }
      }
    }
    std::size_t k = 1;
    for (auto it = clients.begin(); it != clients.end(); ++k) {
      Client& c = *it;
      const short ev = k < polls.size() ? polls[k].revents : 0;
      bool keep = true;
      if (!c.replying && (ev & (POLLIN | POLLHUP | POLLERR))) keep = on_readable(c, root);
      if (keep && c.replying && (ev & (POLLOUT | POLLERR | POLLHUP) || c.sent == 0)) keep = on_writable(c);
      if (keep && !c.replying && seconds(now - c.since) > kRequestSeconds) {
        log_request(c, c.in.substr(0, c.in.find('\r')), 408,
                    "no whole request within " + std::to_string(int(kRequestSeconds)) + " s");
        reply_text(c, 408, "GET", "request timeout\n");
        keep = on_writable(c);
      }
      if (keep && c.replying && seconds(now - c.progress) > kStallSeconds)
        keep = false;  // a reader that stopped reading
      it = keep ? std::next(it) : clients.erase(it);
    }
  }
  clients.clear();
  ::close(fd);
  std::printf("softlab view: stopped serving\n");
  return 0;
}

}  // namespace softlab::cli
