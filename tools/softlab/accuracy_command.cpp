// SPDX-License-Identifier: MIT
// softlab accuracy: the lab's studies, by name from their table (lab/studies.hpp).
#include "commands.hpp"
#include "lab/studies.hpp"
#include "run/thread_limit.hpp"

#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>

namespace softlab::cli {

namespace {

struct AccuracyArgs {
  std::vector<std::string> studies{"all"};
  std::string out = "softlab-accuracy";  // in the working folder: never the committed results/accuracy
  bool quick = false;
  int threads = 0;
};

int accuracy_command(const AccuracyArgs& a) {
  std::vector<const lab::StudyInfo*> chosen;  // every name checked before minutes of work
  for (const std::string& s : a.studies) {
    if (s == "all")
      for (const lab::StudyInfo& info : lab::studies()) chosen.push_back(&info);
    else
      chosen.push_back(&lab::find_study(s));
  }
  const ThreadLimit limit(a.threads);
  lab::StudyOptions o;
  o.out = a.out;
  o.quick = a.quick;
  const auto t0 = std::chrono::steady_clock::now();
  if (lab::run_studies(chosen, o, std::cout) != 0) return 0;  // another MPI rank: rank 0 reports
  std::printf("accuracy: %zu stud%s in %.1f s, CSV files in %s\n", chosen.size(), chosen.size() == 1 ? "y" : "ies",
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), a.out.c_str());
  return 0;
}

}  // namespace

Handler add_accuracy(CLI::App& sub) {
  auto a = std::make_shared<AccuracyArgs>();
  std::string names;
  for (const lab::StudyInfo& s : lab::studies()) names += std::string(s.name) + ", ";
  sub.add_option("studies", a->studies, names + "or all")->capture_default_str();
  sub.add_option("--out", a->out, "Folder for the CSV files")->capture_default_str();
  sub.add_flag("--quick", a->quick, "Small versions of every study (seconds, for tests)");
  add_threads_option(sub, a->threads);
  return [a] { return accuracy_command(*a); };
}

}  // namespace softlab::cli
