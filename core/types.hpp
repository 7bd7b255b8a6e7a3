// SPDX-License-Identifier: MIT
// The project's basic types: points, indices, CSR lists, the entries of small tables and the
// lookups in them. Every layer uses them.
#pragma once

#include "core/errors.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products

#include <cstdint>
#include <iterator>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace softlab {

// The numeric core is written once and instantiated for float and double, so the accuracy lab
// can compare both in one binary (docs/design.md, "Numbers and units").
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

// "a, b, c": the names of a table's entries ({name, ...}), for "expected one of" messages.
template <class Table>
[[nodiscard]] std::string joined_names(const Table& table, std::string_view separator = ", ") {
  std::string out;
  for (const auto& entry : table) {
    if (!out.empty()) out += separator;
    out += entry.name;
  }
  return out;
}

// Lookups by name follow one convention: find_X(name) returns the entry or throws InputError
// naming the known ones; try_X(name) returns a pointer, nullptr when there is none.
// The entry of `table` called `name`, or nullptr.
template <class Table>
[[nodiscard]] auto try_named(const Table& table, std::string_view name) -> decltype(&*std::begin(table)) {
  for (const auto& entry : table)
    if (entry.name == name) return &entry;
  return nullptr;
}

// The entry called `name`; throws InputError "unknown WHAT 'name' (expected one of: ...)".
template <class Table>
[[nodiscard]] const auto& named_entry(const Table& table, std::string_view name, std::string_view what) {
  if (const auto* entry = try_named(table, name)) return *entry;
  throw InputError("unknown " + std::string(what) + " '" + std::string(name) +
                   "' (expected one of: " + joined_names(table) + ")");
}

}  // namespace softlab
