// Basic numeric types shared by the solver, the meshes and the neighbour-search backends.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products

#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace softlab {

// The numeric core is written once and instantiated for float and double, so the accuracy lab
// can compare both in one binary (DESIGN.md, "Numbers and units").
template <class Real>
using Vec3 = Eigen::Matrix<Real, 3, 1>;  // 12 or 24 bytes, no alignment requirement
using Vec3d = Vec3<double>;

using Index = std::uint32_t;

// Compressed sparse rows: the items of row i are items[offsets[i] .. offsets[i+1]).
struct Csr {
  std::vector<Index> offsets{0};
  std::vector<Index> items;

  [[nodiscard]] std::size_t rows() const { return offsets.size() - 1; }
  [[nodiscard]] std::span<const Index> row(std::size_t i) const {
    return {items.data() + offsets[i], items.data() + offsets[i + 1]};
  }
  [[nodiscard]] std::size_t row_size(std::size_t i) const { return offsets[i + 1] - offsets[i]; }
};

// Every error a user can cause (a file, a scene field, an argument) is reported as this, with a
// message that names the file and line or the field.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace softlab
