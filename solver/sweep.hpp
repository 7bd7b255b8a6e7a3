// Branch-free sweeps, for passes over points that almost never find what they look for (the
// state check, the colliders' test before their response).
#pragma once

#include <cstddef>

namespace softlab {

// How many i of [0, n) satisfy pred(i). An integer sum of the tests, which the compiler runs
// eight doubles at a time with no branch per item; a bool |= of the same tests stayed scalar,
// at twice the time, as did eight floating-point sums kept apart.
template <class Pred>
[[nodiscard]] std::size_t count_where(std::size_t n, Pred&& pred) {
  std::size_t count = 0;
  for (std::size_t i = 0; i < n; ++i) count += pred(i) ? 1 : 0;
  return count;
}

}  // namespace softlab
