// SPDX-License-Identifier: MIT
#include "core/locks.hpp"

#include "core/errors.hpp"
#include "core/unique_fd.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

namespace softlab::files {

namespace fs = std::filesystem;

namespace {

constexpr const char* kLockName = ".softlab.lock";

[[noreturn]] void refuse(const fs::path& shown, unsigned mode) {
  throw IoError(shown.string() + ": is " + kind_of(mode) + ", not a regular file; softlab writes only regular files");
}

}  // namespace

// ---- locks and scratch folders -------------------------------------------------------------

namespace {

// Opens (making it) the lock file `name` of `folder` and takes the lock; -1 when another holds it,
// with its pid in `holder`.
int take_lock(const Folder& folder, const std::string& name, bool exclusive, std::string& holder) {
  UniqueFd fd(::openat(folder.fd(), name.c_str(), O_RDWR | O_CREAT | O_NOFOLLOW | O_CLOEXEC | O_NONBLOCK, 0644));
  if (fd.fd < 0) {
    if (errno == ELOOP) refuse(folder / name, S_IFLNK);
    throw IoError((folder / name).string() + ": cannot be opened (" + std::string(std::strerror(errno)) + ")");
  }
  struct stat st {};
  if (::fstat(fd.fd, &st) != 0 || !S_ISREG(st.st_mode)) refuse(folder / name, st.st_mode);
  if (::flock(fd.fd, (exclusive ? LOCK_EX : LOCK_SH) | LOCK_NB) != 0) {
    char pid[32] = {};
    const ssize_t n = ::pread(fd.fd, pid, sizeof pid - 1, 0);
    holder = n > 0 ? std::string(pid, static_cast<std::size_t>(n)) : "";
    while (!holder.empty() && (holder.back() == '\n' || holder.back() == ' ')) holder.pop_back();
    return -1;
  }
  if (exclusive) {
    const std::string text = std::to_string(::getpid()) + "\n";
    if (::ftruncate(fd.fd, 0) == 0) (void)!::pwrite(fd.fd, text.data(), text.size(), 0);
  }
  return fd.release();
}

}  // namespace

FolderLock::FolderLock(const Folder& folder, std::string_view what, std::string_view part) {
  std::string holder;
  const auto refused = [&] {
    throw InputError(folder.path().string() + ": another " + std::string(what) + " is writing there (pid " +
                     (holder.empty() ? "unknown" : holder) + "); wait for it to end, or give another folder");
  };
  fd_ = take_lock(folder, kLockName, part.empty(), holder);
  if (fd_ < 0) refused();
  if (part.empty()) return;
  part_fd_ = take_lock(folder, ".softlab-" + std::string(part) + ".lock", true, holder);
  if (part_fd_ < 0) {
    ::close(fd_);
    fd_ = -1;
    refused();
  }
}

FolderLock::~FolderLock() {
  if (part_fd_ >= 0) ::close(part_fd_);
  if (fd_ >= 0) ::close(fd_);
}

std::size_t remove_stale_scratch(const fs::path& base, std::string_view prefix) {
  std::size_t removed = 0;
  DIR* dir = ::opendir(base.c_str());
  if (!dir) return 0;
  const std::string start = std::string(prefix) + "-";
  std::vector<std::string> stale;
  while (const dirent* e = ::readdir(dir)) {
    const std::string name = e->d_name;
    if (name.rfind(start, 0) != 0) continue;
    struct stat st {};
    if (::fstatat(::dirfd(dir), name.c_str(), &st, AT_SYMLINK_NOFOLLOW) != 0 || !S_ISDIR(st.st_mode) ||
        st.st_uid != ::geteuid())
      continue;
    const std::string lock = name + "/" + kLockName;
    const UniqueFd fd(::openat(::dirfd(dir), lock.c_str(), O_RDWR | O_NOFOLLOW | O_CLOEXEC | O_NONBLOCK));
    if (fd.fd < 0) {
      // No lock yet: a folder being made this instant, or one left before it was locked. Only
      // the second is old.
      const auto age = std::chrono::system_clock::now().time_since_epoch() - std::chrono::seconds(st.st_mtime);
      if (age > std::chrono::hours(1)) stale.push_back(name);
      continue;
    }
    if (::flock(fd.fd, LOCK_EX | LOCK_NB) == 0) stale.push_back(name);  // no live holder
  }
  ::closedir(dir);
  for (const std::string& name : stale) {
    std::error_code ec;
    if (fs::remove_all(base / name, ec) > 0 && !ec) ++removed;  // remove_all never follows a link
  }
  return removed;
}

ScratchFolder::ScratchFolder(std::string_view prefix) {
  std::error_code ec;
  fs::path base = fs::temp_directory_path(ec);
  if (ec) base = "/tmp";
  (void)remove_stale_scratch(base, prefix);
  std::string templ = (base / (std::string(prefix) + "-XXXXXX")).string();
  if (!::mkdtemp(templ.data()))
    throw IoError(templ + ": cannot make a scratch folder (" + std::string(std::strerror(errno)) + ")");
  folder_ = std::make_unique<Folder>(Folder::user(templ));
  lock_ = std::make_unique<FolderLock>(*folder_, "process");
}

ScratchFolder::~ScratchFolder() {
  const fs::path p = folder_ ? folder_->path() : fs::path();
  lock_.reset();
  folder_.reset();
  std::error_code ec;
  if (!p.empty()) fs::remove_all(p, ec);
}

}  // namespace softlab::files
