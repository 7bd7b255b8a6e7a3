// SPDX-License-Identifier: MIT
// A run stopped by SIGTERM or Ctrl-C (SIGINT) finishes its frame, keeps every row, marks the run
// as interrupted and exits with 128 + the signal: tested on a real child process.
#include "test_util.hpp"

#include <gtest/gtest.h>

#include <spawn.h>
#include <sys/wait.h>
#include <chrono>
#include <csignal>
#include <fstream>
#include <sstream>
#include <thread>

extern char** environ;

namespace softlab {
namespace {

std::vector<std::string> lines_of(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::vector<std::string> out;
  std::string line;
  while (std::getline(in, line)) out.push_back(line);
  return out;
}

// Starts the softlab binary with `args` as a child process; its pid, or -1.
pid_t spawn_softlab(std::vector<std::string> args) {
  args.insert(args.begin(), SOFTLAB_BINARY);
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  return posix_spawn(&pid, SOFTLAB_BINARY, nullptr, nullptr, argv.data(), environ) == 0 ? pid : -1;
}

void stop_a_run_with(int sig) {
  test::TempDir dir;
  const auto csv = dir.path() / "run.csv";
  const auto summary = dir.path() / "run.summary.json";
  const pid_t pid = spawn_softlab({"run", "default", "--frames", "1000000", "--threads", "1", "--csv", csv.string()});
  ASSERT_GT(pid, 0) << "could not start " << SOFTLAB_BINARY;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (lines_of(csv).size() < 12 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_GE(lines_of(csv).size(), 12u) << "the run did not start writing rows";
  ASSERT_EQ(kill(pid, sig), 0);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status)) << "killed instead of stopping cleanly";
  EXPECT_EQ(WEXITSTATUS(status), 128 + sig);

  const std::string json = test::read_text(summary);
  EXPECT_NE(json.find("\"status\": \"interrupted\""), std::string::npos) << json;
  EXPECT_NE(json.find("\"interrupted_by_signal\": " + std::to_string(sig)), std::string::npos) << json;
  const auto pos = json.find("\"frames_done\": ");
  ASSERT_NE(pos, std::string::npos);
  const int frames_done = std::stoi(json.substr(pos + 15));
  EXPECT_GT(frames_done, 0);
  const auto rows = lines_of(csv);
  ASSERT_EQ(rows.size(), static_cast<std::size_t>(frames_done) + 2);  // header + frame 0 + done
  const auto columns = std::count(rows[0].begin(), rows[0].end(), ',');
  for (const std::string& row : rows) EXPECT_EQ(std::count(row.begin(), row.end(), ','), columns) << row;
  EXPECT_EQ(test::read_text(csv).back(), '\n');  // the last row is whole
  EXPECT_FALSE(std::filesystem::exists(summary.string() + ".tmp"));
}

TEST(StopSignals, SigtermFinishesTheFrameAndKeepsEveryRow) { stop_a_run_with(SIGTERM); }
TEST(StopSignals, CtrlCFinishesTheFrameAndKeepsEveryRow) { stop_a_run_with(SIGINT); }

TEST(StopSignals, ASweepStoppedBySigtermKeepsEveryFinishedRun) {
  test::TempDir dir;
  const auto out = dir.path() / "sweep";
  // Four short runs, then two that would take minutes: SIGTERM comes while the long ones run.
  const pid_t pid = spawn_softlab(
      {"sweep", "default", "--set", "frames=5,5,5,5,200000,200000", "--jobs", "1", "--out", out.string()});
  ASSERT_GT(pid, 0) << "could not start " << SOFTLAB_BINARY;
  const auto summary = out / "summary.csv";
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  const auto data_rows = [&] {
    std::size_t n = 0;
    for (const auto& l : lines_of(summary)) n += (!l.empty() && l[0] != '#' && l.rfind("run,", 0) != 0) ? 1 : 0;
    return n;
  };
  while ((data_rows() < 4 || lines_of(out / "run4_frames-200000.csv").size() < 5) &&
         std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_EQ(data_rows(), 4u) << "the short runs did not finish";
  ASSERT_EQ(kill(pid, SIGTERM), 0);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 128 + SIGTERM);
  // The four finished runs and the interrupted one are in the summary; the last never started.
  const std::string text = test::read_text(summary);
  EXPECT_EQ(data_rows(), 5u) << text;
  EXPECT_NE(text.find("interrupted"), std::string::npos) << text;
  EXPECT_FALSE(std::filesystem::exists(out / "run5_frames-200000.csv"));
}

TEST(Summary, ACompletedRunSaysSo) {
  test::TempDir dir;
  const auto csv = dir.path() / "ok.csv";
  const std::string cmd =
      std::string(SOFTLAB_BINARY) + " run default --frames 3 --csv " + csv.string() + " > /dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const std::string json = test::read_text(dir.path() / "ok.summary.json");
  EXPECT_NE(json.find("\"status\": \"completed\""), std::string::npos) << json;
  EXPECT_NE(json.find("\"frames_done\": 3"), std::string::npos) << json;
}

}  // namespace
}  // namespace softlab
