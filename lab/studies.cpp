#include "lab/studies.hpp"

#include "solver/types.hpp"

#include <array>
#include <string>

namespace softlab::lab {

namespace {
constexpr std::array<std::string_view, 5> kStudies{"error", "stability", "drift", "precision", "variants"};
}

std::span<const std::string_view> study_names() { return kStudies; }

void run_study(std::string_view name, const StudyOptions& o, std::ostream& log) {
  if (name == "error") return error_study(o, log);
  if (name == "stability") return stability_study(o, log);
  if (name == "drift") return drift_study(o, log);
  if (name == "precision") return precision_study(o, log);
  if (name == "variants") return variants_study(o, log);
  std::string names;
  for (auto n : kStudies) names += (names.empty() ? "" : ", ") + std::string(n);
  throw InputError("unknown study '" + std::string(name) + "' (expected one of: " + names + ", all)");
}

}  // namespace softlab::lab
