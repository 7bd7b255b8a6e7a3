// SPDX-License-Identifier: MIT
// The reference solution of a lab case: classical RK4 at a step 64× below the smallest step the
// study tries (8× in quick mode), in double, computed once per process and cached.
#pragma once

#include "lab/cases.hpp"

#include <iosfwd>
#include <vector>

namespace softlab::lab {

struct Reference {
  double dt = 0;
  std::vector<Vec3d> positions;  // at c.duration
  double seconds = 0;            // its wall time
};

[[nodiscard]] const Reference& reference_for(const Case& c, bool quick, std::ostream& log);

}  // namespace softlab::lab
