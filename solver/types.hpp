// The solver's basic types are the neighbour-search layer's (neighbors/types.hpp): one Vec3, one
// Index, one Csr and one pair of error kinds through every layer.
#pragma once

#include "neighbors/types.hpp"

#include <string_view>

namespace softlab {

// One allowed value of a choice key, or one entry of a small table: a name and what it means.
struct Choice {
  std::string_view name;
  std::string_view doc;
};

}  // namespace softlab
