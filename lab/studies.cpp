#include "lab/studies.hpp"

#include <array>
#include <string>

namespace softlab::lab {

namespace {
constexpr std::array<StudyInfo, 5> kStudies{{
    {"error", error_study, "error against a converged reference and cost per step, per integrator and step"},
    {"stability", stability_study, "largest stable step against spring stiffness 10 ... 10^9, per integrator"},
    {"drift", drift_study, "energy and volume of an undamped closed body over 100,000 steps"},
    {"precision", precision_study, "float against double: error and speed on the same cases"},
    {"variants", variants_study, "the seed's model variants against the consistent forms"},
}};
}  // namespace

std::span<const StudyInfo> studies() { return kStudies; }

const StudyInfo& find_study(std::string_view name) {
  if (const StudyInfo* s = find_named(kStudies, name)) return *s;
  throw InputError("unknown study '" + std::string(name) + "' (expected one of: " + joined_names(kStudies) +
                   ", all)");
}

}  // namespace softlab::lab
