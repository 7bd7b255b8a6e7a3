// SPDX-License-Identifier: MIT
#include "core/files.hpp"

#include "core/errors.hpp"
#include "core/limits.hpp"
#include "core/unique_fd.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <utility>

namespace softlab::files {

namespace fs = std::filesystem;

namespace {

std::string error_text(int err) { return std::strerror(err); }

// "12.3 MB": a size for messages.
std::string bytes_text(double b) {
  char buf[32];
  if (b >= 1e9)
    std::snprintf(buf, sizeof buf, "%.2f GB", b / 1e9);
  else if (b >= 1e6)
    std::snprintf(buf, sizeof buf, "%.1f MB", b / 1e6);
  else
    std::snprintf(buf, sizeof buf, "%.0f bytes", b);
  return buf;
}

std::string read_all(int fd, const fs::path& file, double max_bytes) {
  struct stat st {};
  if (::fstat(fd, &st) != 0) throw InputError(file.string() + ": cannot be read (" + error_text(errno) + ")");
  if (S_ISDIR(st.st_mode)) throw InputError(file.string() + ": is a directory, not a file");
  if (!S_ISREG(st.st_mode))
    throw InputError(file.string() + ": is " + kind_of(st.st_mode) +
                     ", not a regular file (softlab reads only regular files)");
  const double cap = max_bytes > 0 ? max_bytes : limit(LimitKind::input_bytes);
  const auto over = [&](double size) {
    throw InputError(file.string() + ": " + bytes_text(size) + " is over the limit of " + bytes_text(cap) +
                     " for one file (" + limit_hint(LimitKind::input_bytes) + ")");
  };
  if (static_cast<double>(st.st_size) > cap) over(static_cast<double>(st.st_size));
  ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) & ~O_NONBLOCK);
  std::string bytes;
  bytes.reserve(static_cast<std::size_t>(st.st_size));
  char buf[65536];
  while (true) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw InputError(file.string() + ": read error (" + error_text(errno) + ")");
    if (n == 0) break;
    bytes.append(buf, static_cast<std::size_t>(n));
    if (static_cast<double>(bytes.size()) > cap) over(static_cast<double>(bytes.size()));  // a file that grows (/proc)
  }
  return bytes;
}

// Opens `name` in `dir` (AT_FDCWD: a path) for reading without blocking on a FIFO or device.
std::string read_at(int dir, const fs::path& name, const fs::path& shown, const ReadOptions& o) {
  const int flags = O_RDONLY | O_CLOEXEC | O_NONBLOCK | O_NOCTTY | (o.follow_link ? 0 : O_NOFOLLOW);
  const UniqueFd fd(::openat(dir, name.c_str(), flags));
  if (fd.fd < 0) {
    const int err = errno;
    if (err == ENOENT) throw InputError(shown.string() + ": no such file");
    if (err == ELOOP && !o.follow_link)
      throw InputError(shown.string() + ": is a symbolic link; softlab does not follow links in a folder it writes");
    if (err == ELOOP) throw InputError(shown.string() + ": too many levels of symbolic links");
    if (err == ENAMETOOLONG) throw InputError(shown.string() + ": the file name is too long");
    throw InputError(shown.string() + ": cannot be opened for reading (" + error_text(err) + ")");
  }
  return read_all(fd.fd, shown, o.max_bytes);
}

[[noreturn]] void refuse_target(const fs::path& shown, unsigned mode) {
  if (S_ISLNK(mode))
    throw IoError(shown.string() +
                  ": is a symbolic link; softlab does not write through links in a folder it "
                  "writes (remove the link)");
  throw IoError(shown.string() + ": is " + kind_of(mode) + ", not a regular file; softlab writes only regular files");
}

std::atomic<unsigned> g_temp_counter{0};

// A temporary file in `dir`, created exclusively and never through a link.
std::pair<int, std::string> create_temp(int dir, const fs::path& shown) {
  for (int attempt = 0; attempt < 100; ++attempt) {
    const std::string name = ".softlab-" + std::to_string(::getpid()) + "-" + std::to_string(g_temp_counter++) + ".tmp";
    const int fd = ::openat(dir, name.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
    if (fd >= 0) return {fd, name};
    if (errno != EEXIST) throw IoError(shown.string() + ": cannot be opened for writing (" + error_text(errno) + ")");
  }
  throw IoError(shown.string() + ": cannot make a temporary file beside it");
}

void write_fd(int fd, std::string_view bytes, const fs::path& shown) {
  while (!bytes.empty()) {
    const ssize_t n = ::write(fd, bytes.data(), bytes.size());
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw IoError(shown.string() + ": write failed (" + error_text(n < 0 ? errno : ENOSPC) + ")");
    bytes.remove_prefix(static_cast<std::size_t>(n));
  }
}

}  // namespace

std::string kind_of(unsigned mode) {
  if (S_ISREG(mode)) return "a regular file";
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISLNK(mode)) return "a symbolic link";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a file";
}

std::string read_file(const fs::path& file, const ReadOptions& options) {
  if (file.empty()) throw InputError("an empty file name");
  return read_at(AT_FDCWD, file, file, options);
}

// ---- Folder --------------------------------------------------------------------------------

struct Folder::Descriptor {
  int fd;
  explicit Descriptor(int f) : fd(f) {}
  Descriptor(const Descriptor&) = delete;
  Descriptor& operator=(const Descriptor&) = delete;
  ~Descriptor() { ::close(fd); }
};

int Folder::fd() const { return fd_->fd; }

Folder Folder::user(const fs::path& dir) {
  const fs::path d = dir.empty() ? fs::path(".") : dir;
  std::error_code ec;
  fs::create_directories(d, ec);
  const int fd = ::open(d.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) {
    const int err = errno;
    struct stat st {};
    if (::stat(d.c_str(), &st) == 0 && !S_ISDIR(st.st_mode))
      throw IoError(d.string() + ": is " + kind_of(st.st_mode) + ", not a folder");
    throw IoError(d.string() + ": cannot be created or opened as a folder (" + (ec ? ec.message() : error_text(err)) +
                  ")");
  }
  return Folder(std::make_shared<const Descriptor>(fd), d);
}

Folder Folder::sub(std::string_view name) const {
  check_name(name);
  const std::string n(name);
  const fs::path shown = *this / name;
  if (::mkdirat(fd(), n.c_str(), 0777) != 0 && errno != EEXIST)
    throw IoError(shown.string() + ": cannot be created (" + error_text(errno) + ")");
  const int sub = ::openat(fd(), n.c_str(), O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
  if (sub < 0) {
    const int err = errno;
    struct stat st {};
    if (::fstatat(fd(), n.c_str(), &st, AT_SYMLINK_NOFOLLOW) == 0 && !S_ISDIR(st.st_mode))
      refuse_target(shown, st.st_mode);
    throw IoError(shown.string() + ": cannot be opened as a folder (" + error_text(err) + ")");
  }
  return Folder(std::make_shared<const Descriptor>(sub), shown);
}

bool Folder::has(std::string_view name) const {
  struct stat st {};
  return ::fstatat(fd(), std::string(name).c_str(), &st, AT_SYMLINK_NOFOLLOW) == 0;
}

std::string Folder::read(std::string_view name) const {
  check_name(name);
  ReadOptions o;
  o.follow_link = false;
  return read_at(fd(), std::string(name), *this / name, o);
}

std::string Folder::take(std::string_view name) const {
  std::string bytes = read(name);
  ::unlinkat(fd(), std::string(name).c_str(), 0);
  return bytes;
}

// ---- Output --------------------------------------------------------------------------------

Output Output::user(const fs::path& file) {
  if (file.empty() || !file.has_filename())
    throw IoError("'" + file.string() + "': not a file name to write (it names a folder)");
  fs::path p = file;
  for (int hops = 0;; ++hops) {  // a link the user named is followed to a regular file
    struct stat st {};
    if (::lstat(p.c_str(), &st) != 0) {
      if (errno == ENOENT || errno == ENOTDIR) break;  // a new file (its folder is made below)
      throw IoError(file.string() + ": cannot be opened for writing (" + error_text(errno) + ")");
    }
    if (S_ISREG(st.st_mode)) break;
    if (!S_ISLNK(st.st_mode)) refuse_target(file, st.st_mode);
    if (hops == 16) throw IoError(file.string() + ": too many levels of symbolic links");
    std::error_code ec;
    const fs::path target = fs::read_symlink(p, ec);
    if (ec) throw IoError(file.string() + ": cannot read the link (" + ec.message() + ")");
    p = target.is_absolute() ? target : p.parent_path() / target;
  }
  if (!p.has_filename()) throw IoError(file.string() + ": not a file name to write");
  return Output(Folder::user(p.parent_path()), p.filename().string(), file);
}

Output Output::in(const Folder& folder, std::string_view name) {
  check_name(name);
  return Output(folder, std::string(name), folder / name);
}

void Output::check_target() const {
  struct stat st {};
  if (::fstatat(folder_.fd(), name_.c_str(), &st, AT_SYMLINK_NOFOLLOW) == 0 && !S_ISREG(st.st_mode))
    refuse_target(shown_, st.st_mode);
}

void Output::write_atomic(std::string_view bytes) const {
  check_target();
  auto [fd, temp] = create_temp(folder_.fd(), shown_);
  const auto discard = [&, fd = fd, temp = temp] {
    ::close(fd);
    ::unlinkat(folder_.fd(), temp.c_str(), 0);
  };
  try {
    write_fd(fd, bytes, shown_);
  } catch (...) {
    discard();
    throw;
  }
  if (::close(fd) != 0) {
    const int err = errno;
    ::unlinkat(folder_.fd(), temp.c_str(), 0);
    throw IoError(shown_.string() + ": write failed (" + error_text(err) + ")");
  }
  if (::renameat(folder_.fd(), temp.c_str(), folder_.fd(), name_.c_str()) != 0) {
    const int err = errno;
    ::unlinkat(folder_.fd(), temp.c_str(), 0);
    throw IoError(shown_.string() + ": cannot rename the temporary file over it (" + error_text(err) + ")");
  }
}

Stream Output::open() const {
  check_target();
  UniqueFd fd(::openat(folder_.fd(), name_.c_str(),
                       O_WRONLY | O_CREAT | O_TRUNC | O_NOFOLLOW | O_CLOEXEC | O_NONBLOCK | O_NOCTTY, 0666));
  if (fd.fd < 0) {
    if (errno == ELOOP) refuse_target(shown_, S_IFLNK);
    throw IoError(shown_.string() + ": cannot be opened for writing (" + error_text(errno) + ")");
  }
  struct stat st {};
  if (::fstat(fd.fd, &st) != 0 || !S_ISREG(st.st_mode)) refuse_target(shown_, st.st_mode);  // swapped in between
  ::fcntl(fd.fd, F_SETFL, ::fcntl(fd.fd, F_GETFL) & ~O_NONBLOCK);
  return Stream(fd.release(), shown_);
}

// ---- Stream --------------------------------------------------------------------------------

Stream::Stream(Stream&& other) noexcept : fd_(std::exchange(other.fd_, -1)), path_(std::move(other.path_)) {}

Stream::~Stream() {
  if (fd_ >= 0) ::close(fd_);
}

void Stream::write(std::string_view bytes) {
  if (fd_ < 0) throw IoError(path_.string() + ": write after close");
  write_fd(fd_, bytes, path_);
}

void Stream::close() {
  if (fd_ < 0) return;
  const int fd = std::exchange(fd_, -1);
  if (::close(fd) != 0) throw IoError(path_.string() + ": write failed (" + error_text(errno) + ")");
}

// ---- names ---------------------------------------------------------------------------------

std::string safe_name(std::string_view text, std::string_view fallback, std::size_t max_length) {
  std::string out;
  for (char c : text.substr(0, std::min<std::size_t>(max_length, 200)))
    out += (std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '_') ? c : '-';
  if (!out.empty() && out[0] == '.') out[0] = '_';
  if (out.empty()) return fallback.empty() ? std::string("softlab") : safe_name(fallback, "softlab", max_length);
  return out;
}

void check_name(std::string_view name) {
  if (name.empty() || name == "." || name == ".." || name.find('/') != std::string_view::npos ||
      name.find('\0') != std::string_view::npos || name.size() > 255)
    throw InputError("'" + std::string(name.substr(0, 300)) + "' is not a file name (one path component)");
}

// ---- identity ------------------------------------------------------------------------------

bool same_file(const fs::path& a, const fs::path& b) {
  // A spelling through a folder that does not exist yet ("out/../x.csv") names, once written, what
  // its lexical form names: both are tried.
  std::error_code ec;
  const auto normal = [&](const fs::path& p) { return fs::absolute(p, ec).lexically_normal(); };
  const auto exists = [&](const fs::path& p, struct stat& st) {
    return ::stat(p.c_str(), &st) == 0 || ::stat(normal(p).c_str(), &st) == 0;
  };
  struct stat sa {
  }, sb{};
  const bool ea = exists(a, sa), eb = exists(b, sb);
  if (ea && eb) return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
  if (ea != eb) return false;
  std::error_code e1, e2;
  const fs::path ca = fs::weakly_canonical(normal(a), e1), cb = fs::weakly_canonical(normal(b), e2);
  return e1 || e2 ? normal(a) == normal(b) : ca == cb;
}

void IoPlan::input(const fs::path& file, std::string what) {
  if (!file.empty()) entries_.push_back({file, std::move(what), false});
}

void IoPlan::output(const fs::path& file, std::string what) {
  if (!file.empty()) entries_.push_back({file, std::move(what), true});
}

void IoPlan::check() const {
  for (std::size_t i = 0; i < entries_.size(); ++i)
    for (std::size_t j = 0; j < i; ++j) {
      const Entry &a = entries_[j], &b = entries_[i];
      if (!(a.output || b.output) || !same_file(a.path, b.path)) continue;
      const Entry& out = b.output ? b : a;
      const Entry& other = b.output ? a : b;
      throw UsageError(out.what + " " + out.path.string() + ": is also " + other.what + " (" + other.path.string() +
                       (other.output ? "); give each output its own file" : "); softlab never writes over its input"));
    }
}

}  // namespace softlab::files
