// SPDX-License-Identifier: MIT
// Every file softlab reads or writes goes through here, so that no path from outside can make it
// read a device, write through a link someone planted, replace a node that was not its own, or
// overwrite one of its own inputs.
//
// Reading: only regular files (a link to one is followed, unless the file lies in a folder
// softlab owns), never blocking on a FIFO or device, and no larger than the input_bytes limit.
//
// Writing: an output is a name in an open folder. Two kinds of folder and file:
//   * what the user named (--csv FILE, --out DIR): created when missing; a link to a regular file
//     or folder is followed, as a shell would; a target that is not a regular file (a device, a
//     FIFO, a folder, a socket) is refused before anything is opened for writing;
//   * what softlab names inside a folder it owns (a sweep's run files, a frames folder's files,
//     a page's lib/ and data/): never through a link (O_NOFOLLOW at every step below the user's
//     folder), and only single names, never paths.
// Whole files are written to a temporary file beside the target and renamed over it, so a crash
// never leaves a half-written file under the final name; the temporary file is removed on every
// failure. Streams (CSV rows) are flushed row by row.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace softlab::files {

// "a directory", "a character device", "a FIFO", ...: what a file system entry is, for messages.
[[nodiscard]] std::string kind_of(unsigned mode);

struct ReadOptions {
  double max_bytes = 0;     // 0: the input_bytes limit (core/limits.hpp)
  bool follow_link = true;  // false: a link is refused (a file in a folder softlab owns)
};

// The whole of a regular file. InputError naming the file when it is missing, is not a regular
// file (a directory, a device, a FIFO, or a link to one), cannot be read, or is over the limit.
[[nodiscard]] std::string read_file(const std::filesystem::path& file, const ReadOptions& options = {});

class Stream;

// An open folder to write into. Copies share the open descriptor.
class Folder {
 public:
  // A folder the user named: created with its parents when missing; links followed.
  // IoError when it cannot be made or opened, or names something that is not a folder.
  [[nodiscard]] static Folder user(const std::filesystem::path& dir);
  // A folder of this one that softlab owns: made when missing; an entry of that name that is a
  // link or not a folder is refused (IoError).
  [[nodiscard]] Folder sub(std::string_view name) const;

  [[nodiscard]] const std::filesystem::path& path() const { return path_; }
  [[nodiscard]] int fd() const;
  [[nodiscard]] std::filesystem::path operator/(std::string_view name) const { return path_ / std::string(name); }

  // Whether `name` exists here (a link counts, and is not followed).
  [[nodiscard]] bool has(std::string_view name) const;
  // A regular file of this folder, never through a link (ReadOptions::follow_link = false).
  [[nodiscard]] std::string read(std::string_view name) const;
  // Reads `name` and removes it (a scratch file on its way elsewhere).
  [[nodiscard]] std::string take(std::string_view name) const;

 private:
  struct Descriptor;
  Folder(std::shared_ptr<const Descriptor> fd, std::filesystem::path path)
      : fd_(std::move(fd)), path_(std::move(path)) {}
  std::shared_ptr<const Descriptor> fd_;
  std::filesystem::path path_;
};

// Where one output goes: a name in an open folder.
class Output {
 public:
  // A file the user named (see the top of this file).
  [[nodiscard]] static Output user(const std::filesystem::path& file);
  // A file softlab names in a folder it owns: never through a link.
  [[nodiscard]] static Output in(const Folder& folder, std::string_view name);

  // The whole file, atomically (a temporary file renamed over the target). IoError naming it.
  void write_atomic(std::string_view bytes) const;
  // Opened for writing from the start (truncated).
  [[nodiscard]] Stream open() const;
  [[nodiscard]] const std::filesystem::path& path() const { return shown_; }

 private:
  Output(Folder folder, std::string name, std::filesystem::path shown)
      : folder_(std::move(folder)), name_(std::move(name)), shown_(std::move(shown)) {}
  void check_target() const;
  Folder folder_;
  std::string name_;
  std::filesystem::path shown_;
};

// A file open for writing. Every failure is an IoError naming the file.
class Stream {
 public:
  Stream(Stream&& other) noexcept;
  Stream& operator=(Stream&&) = delete;
  Stream(const Stream&) = delete;
  ~Stream();
  void write(std::string_view bytes);
  // Closes the file; an error that shows only now (a full disk on a network file system) throws.
  void close();
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }

 private:
  friend class Output;
  Stream(int fd, std::filesystem::path path) : fd_(fd), path_(std::move(path)) {}
  int fd_ = -1;
  std::filesystem::path path_;
};

// A file name made from outside text (a scene's name, a swept value): letters, digits, '.', '-'
// and '_' kept, anything else '-'; at most `max_length` characters (a file system takes 255);
// never empty, "." or "..", never hidden (a leading '.' becomes '_'). `fallback` when empty.
[[nodiscard]] std::string safe_name(std::string_view text, std::string_view fallback, std::size_t max_length = 100);

// Throws InputError unless `name` is one path component: not empty, ".", "..", no '/' or NUL.
void check_name(std::string_view name);

// The inputs and outputs of one command, named before anything is written: an output that is
// also an input, or two outputs that are one file, are refused (UsageError naming both).
class IoPlan {
 public:
  void input(const std::filesystem::path& file, std::string what);
  void output(const std::filesystem::path& file, std::string what);
  void check() const;

 private:
  struct Entry {
    std::filesystem::path path;
    std::string what;
    bool output;
  };
  std::vector<Entry> entries_;
};

// Whether two paths name one file: the same inode when both exist, else the same place.
[[nodiscard]] bool same_file(const std::filesystem::path& a, const std::filesystem::path& b);

}  // namespace softlab::files
