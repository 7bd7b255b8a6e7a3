// The solver's basic types are the neighbour-search layer's (neighbors/types.hpp): one Vec3, one
// Index, one Csr and one pair of error kinds through every layer.
#pragma once

#include "neighbors/types.hpp"

#include <span>
#include <string_view>

namespace softlab {

// One allowed value of a choice key, or one entry of a small table: a name and what it means.
struct Choice {
  std::string_view name;
  std::string_view doc;
};

// The scalars of an array of fixed-size vectors (Vec3, Edge, Triangle), as the kernels read
// them: x0 y0 z0 x1 ...; null for an empty array (whose data() may be null).
template <class Vector>
[[nodiscard]] auto scalars(std::span<Vector> a) {
  return a.empty() ? nullptr : a.data()->data();
}

}  // namespace softlab
