// SPDX-License-Identifier: MIT
// Folders with an owner: a sweep's --out (one sweep or merge at a time) and the private scratch
// folders of an MPI sweep's other ranks.
#pragma once

#include "core/files.hpp"

#include <filesystem>
#include <memory>
#include <string_view>

namespace softlab::files {

// The owner of a folder while a command writes into it: an flock on DIR/.softlab.lock, held
// until destruction (a crash releases it). An exclusive owner (a sweep, a merge) excludes every
// other; shared owners (the shards of one sweep, each also the exclusive owner of its own
// DIR/.softlab-PART.lock) exclude only an exclusive one. A refused owner gets an InputError
// naming the folder and the holder's pid.
class FolderLock {
 public:
  // `part` empty: the folder's exclusive owner; else a shared owner and the only owner of `part`.
  FolderLock(const Folder& folder, std::string_view what, std::string_view part = {});
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;
  ~FolderLock();

 private:
  int fd_ = -1, part_fd_ = -1;
};

// A private scratch folder: made by mkdtemp (mode 0700) in the temporary folder ($TMPDIR) as
// PREFIX-XXXXXX, locked while it lives and removed when it dies. Making one first removes the
// folders of that prefix which this user left behind and no live process holds.
class ScratchFolder {
 public:
  explicit ScratchFolder(std::string_view prefix);
  ScratchFolder(const ScratchFolder&) = delete;
  ScratchFolder& operator=(const ScratchFolder&) = delete;
  ~ScratchFolder();
  [[nodiscard]] const Folder& folder() const { return *folder_; }

 private:
  std::unique_ptr<Folder> folder_;
  std::unique_ptr<FolderLock> lock_;
};

// Removes what ScratchFolder(prefix) would: returns how many folders went.
std::size_t remove_stale_scratch(const std::filesystem::path& base, std::string_view prefix);

}  // namespace softlab::files
