// SPDX-License-Identifier: MIT
// core/files.hpp and core/locks.hpp against hostile paths: devices, FIFOs, planted links, one
// file under two names, a second owner, a dead owner's scratch folder.
#include "core/files.hpp"
#include "core/errors.hpp"
#include "core/limits.hpp"
#include "core/locks.hpp"
#include "test_util.hpp"

#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <string>

namespace softlab::files {
namespace {

namespace fs = std::filesystem;

bool fifo_at(const fs::path& p) {
  struct stat st {};
  return ::lstat(p.c_str(), &st) == 0 && S_ISFIFO(st.st_mode);
}

TEST(ReadFile, OnlyRegularFilesAreRead) {
  const test::TempDir dir;
  const fs::path fifo = dir.path() / "fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // A FIFO with no writer would block open(2) forever; it is refused at once.
  test::expect_input_error([&] { (void)read_file(fifo); }, {"fifo: is a FIFO, not a regular file"});
  test::expect_input_error([] { (void)read_file("/dev/zero"); }, {"/dev/zero: is a character device"});
  fs::create_symlink("/dev/zero", dir.path() / "zero.obj");
  test::expect_input_error([&] { (void)read_file(dir.path() / "zero.obj"); }, {"zero.obj: is a character device"});
  test::expect_input_error([&] { (void)read_file(dir.path()); }, {"is a directory"});
  test::expect_input_error([&] { (void)read_file(dir.path() / "none"); }, {"none: no such file"});
  const fs::path text = dir.file("a.txt", "hello");
  EXPECT_EQ(read_file(text), "hello");
  fs::create_symlink(text, dir.path() / "link.txt");
  EXPECT_EQ(read_file(dir.path() / "link.txt"), "hello");  // a user's link to a regular file
  ReadOptions owned;
  owned.follow_link = false;
  test::expect_input_error([&] { (void)read_file(dir.path() / "link.txt", owned); }, {"is a symbolic link"});
  ReadOptions small;
  small.max_bytes = 4;
  test::expect_input_error([&] { (void)read_file(text, small); }, {"a.txt: 5 bytes is over the limit", "input_bytes"});
}

TEST(Output, ADeviceOrFifoTargetIsRefusedAndLeftAsItWas) {
  const test::TempDir dir;
  const fs::path fifo = dir.path() / "out.csv";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_THROW(Output::user(fifo).write_atomic("x"), IoError);
  EXPECT_THROW((void)Output::user(fifo).open(), IoError);
  EXPECT_TRUE(fifo_at(fifo)) << "the FIFO was replaced";
  try {
    Output::user("/dev/full").write_atomic("x");
    FAIL() << "wrote onto /dev/full";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/full: is a character device, not a regular file"), std::string::npos);
  }
  struct stat st {};
  ASSERT_EQ(::lstat("/dev/full", &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode));
  fs::create_directories(dir.path() / "folder.csv");
  EXPECT_THROW(Output::user(dir.path() / "folder.csv").write_atomic("x"), IoError);
}

TEST(Output, AUsersLinkIsFollowedALinkInAnOwnedFolderNever) {
  const test::TempDir dir;
  const fs::path victim = dir.file("victim.txt", "keep");
  fs::create_symlink(victim, dir.path() / "mine.csv");
  Output::user(dir.path() / "mine.csv").write_atomic("new");  // the user named the link
  EXPECT_EQ(test::read_text(victim), "new");
  EXPECT_TRUE(fs::is_symlink(dir.path() / "mine.csv"));
  test::write_text(victim, "keep");
  const Folder owned = Folder::user(dir.path());
  EXPECT_THROW(Output::in(owned, "mine.csv").write_atomic("planted"), IoError);
  EXPECT_THROW((void)Output::in(owned, "mine.csv").open(), IoError);
  EXPECT_EQ(test::read_text(victim), "keep");
  // A sub-folder planted as a link to another folder is refused, and nothing lands there.
  fs::create_directories(dir.path() / "elsewhere");
  fs::create_directory_symlink(dir.path() / "elsewhere", dir.path() / "lib");
  EXPECT_THROW((void)owned.sub("lib"), IoError);
  EXPECT_TRUE(fs::is_empty(dir.path() / "elsewhere"));
  // Names are names: a path as a name is refused.
  test::expect_input_error([&] { (void)Output::in(owned, "../x"); }, {"is not a file name"});
  test::expect_input_error([&] { (void)owned.sub(".."); }, {"is not a file name"});
}

TEST(Output, AFailedWriteLeavesNoTemporaryFileAndTheOldFileWhole) {
  const test::TempDir dir;
  const fs::path target = dir.file("big.csv", "old");
  const pid_t child = ::fork();
  if (child == 0) {  // a file-size limit: a full disk for this process only
    std::signal(SIGXFSZ, SIG_IGN);
    const rlimit lim{4096, 4096};
    ::setrlimit(RLIMIT_FSIZE, &lim);
    try {
      Output::user(target).write_atomic(std::string(100000, 'x'));
    } catch (const IoError&) {
      ::_exit(5);
    }
    ::_exit(0);
  }
  int status = 0;
  ::waitpid(child, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 5);
  EXPECT_EQ(test::read_text(target), "old");
  for (const auto& e : fs::directory_iterator(dir.path()))
    EXPECT_EQ(e.path().filename().string().find(".softlab-"), std::string::npos) << e.path();
}

TEST(IoPlan, OneFileUnderTwoNamesIsRefusedNamingBoth) {
  const test::TempDir dir;
  const fs::path scene = dir.file("scene.toml", "x");
  fs::create_symlink(scene, dir.path() / "alias.csv");
  fs::create_hard_link(scene, dir.path() / "hard.csv");
  for (const fs::path& out : {dir.path() / "sub/../scene.toml", dir.path() / "alias.csv", dir.path() / "hard.csv"}) {
    IoPlan plan;
    plan.input(scene, "the scene file");
    plan.output(out, "the CSV");
    test::expect_usage_error([&] { plan.check(); },
                             {"the CSV", "is also the scene file", "never writes over its input"});
  }
  IoPlan outputs;  // two outputs that do not exist yet, spelled two ways
  outputs.output(dir.path() / "new.csv", "the CSV");
  outputs.output(dir.path() / "./new.csv", "the summary");
  test::expect_usage_error([&] { outputs.check(); }, {"the summary", "is also the CSV", "its own file"});
  IoPlan apart;
  apart.input(scene, "the scene file");
  apart.output(dir.path() / "run.csv", "the CSV");
  EXPECT_NO_THROW(apart.check());
}

TEST(FolderLock, ASecondOwnerIsRefusedWithTheHoldersPidShardsShare) {
  const test::TempDir dir;
  const Folder f = Folder::user(dir.path());
  {
    const FolderLock first(f, "sweep");
    test::expect_input_error([&] { FolderLock second(f, "sweep"); },
                             {"another sweep is writing there", "pid " + std::to_string(::getpid())});
    test::expect_input_error([&] { FolderLock shard(f, "sweep", "shard-0-of-2"); }, {"another sweep"});
  }
  const FolderLock s0(f, "sweep", "shard-0-of-2");
  const FolderLock s1(f, "sweep", "shard-1-of-2");  // the shards of one sweep write side by side
  test::expect_input_error([&] { FolderLock again(f, "sweep", "shard-0-of-2"); }, {"another sweep"});
  test::expect_input_error([&] { FolderLock whole(f, "sweep"); }, {"another sweep"});
  const test::TempDir other;  // a lock file planted as a link is refused, not opened
  fs::create_symlink("/etc/passwd", other.path() / ".softlab.lock");
  EXPECT_THROW(FolderLock(Folder::user(other.path()), "sweep"), IoError);
}

TEST(ScratchFolder, PrivateRemovedAtTheEndAndADeadOnesLeftoversSwept) {
  const test::TempDir tmp;
  const char* old = std::getenv("TMPDIR");
  const std::string saved = old ? old : "";
  ::setenv("TMPDIR", tmp.path().c_str(), 1);
  fs::path made;
  {
    const ScratchFolder s("softlab-test");
    made = s.folder().path();
    struct stat st {};
    ASSERT_EQ(::stat(made.c_str(), &st), 0);
    EXPECT_EQ(st.st_mode & 0777, 0700u);
    EXPECT_EQ(made.parent_path(), tmp.path());
    EXPECT_EQ(remove_stale_scratch(tmp.path(), "softlab-test"), 0u) << "a live folder is kept";
  }
  EXPECT_FALSE(fs::exists(made));
  fs::create_directories(tmp.path() / "softlab-test-dead01");  // a killed rank's: its lock is free
  test::write_text(tmp.path() / "softlab-test-dead01/.softlab.lock", "12345\n");
  test::write_text(tmp.path() / "softlab-test-dead01/run0.csv", "x");
  fs::create_directories(tmp.path() / "elsewhere");
  fs::create_directory_symlink(tmp.path() / "elsewhere", tmp.path() / "softlab-test-link");
  { const ScratchFolder s("softlab-test"); }
  EXPECT_FALSE(fs::exists(tmp.path() / "softlab-test-dead01"));
  EXPECT_TRUE(fs::exists(tmp.path() / "elsewhere")) << "a link is not followed";
  if (old)
    ::setenv("TMPDIR", saved.c_str(), 1);
  else
    ::unsetenv("TMPDIR");
}

TEST(Names, OutsideTextBecomesASafeFileName) {
  EXPECT_EQ(safe_name("default", "x"), "default");
  EXPECT_EQ(safe_name("../x", "x"), "_.-x");
  EXPECT_EQ(safe_name("/etc/passwd", "x"), "-etc-passwd");
  EXPECT_EQ(safe_name("", "scene"), "scene");
  EXPECT_EQ(safe_name(".hidden", "x"), "_hidden");
  EXPECT_EQ(safe_name(std::string(300, 'a'), "x").size(), 100u);
  test::expect_input_error([] { check_name("a/b"); }, {"not a file name"});
  test::expect_input_error([] { check_name(std::string(256, 'a')); }, {"not a file name"});
  EXPECT_NO_THROW(check_name("run0_alpha-1.csv"));
}

TEST(Limits, AreSetByNameAndCheckedWithTheirName) {
  const double before = limit(LimitKind::runs);
  set_limit("runs=10");
  test::expect_input_error([] { check_limit(LimitKind::runs, 11, "sweep"); },
                           {"sweep: 11 is over the limit of 10 runs", "--limit runs=N"});
  set_limit("runs=" + std::to_string(before));
  test::expect_usage_error([] { set_limit("bogus=1"); }, {"--limit bogus=1", "runs"});
  test::expect_usage_error([] { set_limit("runs=-1"); }, {"positive number"});
}

}  // namespace
}  // namespace softlab::files
