// SPDX-License-Identifier: MIT
// One interface for every fixed-radius neighbour-search backend (docs/design.md, "Neighbour search").
//
// Contract
//  * Points: build() borrows a contiguous array of 3·n reals (a span of Vec3). The caller keeps
//    it alive and unchanged until the next build(); backends that need their own layout copy it.
//  * Question: for each point i, every j != i with |p_i − p_j|² <= r² computed in Real as
//    dx·dx + dy·dy + dz·dz (squared distances, no square root; ties at the radius included).
//    Every backend answers it bit-for-bit alike, so results are interchangeable.
//  * Answer: CSR lists (Csr::offsets, Csr::items); each list ascending, no duplicates, no self.
//    query_pairs() gives the pairs i < j under a threshold <= the build radius, sorted by (i, j);
//    query_points() the indexed points near each of a second set of points (the same test).
//  * Threads: build() and the queries parallelise internally with TBB; the output does not
//    depend on the number of threads. One object must not be used from two threads at once;
//    separate objects are independent.
//  * Cost: one virtual call per build or query, never per point or per neighbour.
//  * Interface: the public calls are not virtual; they validate, check the answer's size, and
//    call the protected do_* hooks each backend implements.
//  * Errors: a radius <= 0 or NaN, or a non-finite point, is refused with InputError.
#pragma once

#include "core/factory_table.hpp"
#include "core/types.hpp"

#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace softlab::neighbors {

struct PointPair {
  Index i, j;  // i < j
  friend bool operator==(const PointPair&, const PointPair&) = default;
};

// Options a backend may read; unknown ones are ignored by the others.
struct BackendOptions {
  int hash_table_size = 0;            // hash: HT per axis; 0 means about ∛n
  std::size_t kdtree_leaf_size = 32;  // kdtree: nanoflann's maximum leaf size (measured best)
  double dynamic_cell_size = 0;       // dynamic_grid: fixed cell edge; 0 means extent / ∛n
};

template <class Real>
class NeighborSearch {
 public:
  virtual ~NeighborSearch() = default;

  [[nodiscard]] virtual std::string_view name() const = 0;

  // Validates the input, then indexes the points for queries of `radius`. Finiteness::known
  // skips the points' finiteness check, for a caller that has just checked these very points
  // (the solver's state at the start of a step); a non-finite point given so is undefined.
  enum class Finiteness { check, known };
  void build(std::span<const Vec3<Real>> points, Real radius, Finiteness finiteness = Finiteness::check);

  // All-points fixed-radius query (see the contract above). A query whose answer cannot fit
  // in memory (estimated from a sample before anything large is allocated) is refused with
  // InputError giving the estimate.
  void query_all(Csr& out) const;

  // Pairs i < j with |p_i − p_j|² <= threshold², threshold in (0, radius], sorted by (i, j).
  void query_pairs(Real threshold, std::vector<PointPair>& out) const;

  // For each outside point q_k (not indexed: a body's points against a collider's vertices),
  // the indexed points j with |q_k − p_j|² <= radius², ascending; row k of `out`. Same rounding
  // as the other queries; a non-finite query point is refused with InputError.
  void query_points(std::span<const Vec3<Real>> queries, Csr& out) const;

  // The most neighbour entries (Σ list lengths) a query may return: 2^31, 8 GiB of indices.
  static constexpr double kMaxEntries = 2147483648.0;

  // An estimate of Σ list lengths of query_all() for this build (exact for small inputs).
  [[nodiscard]] double estimated_entries() const;

  // Bytes held by the index (not counting the caller's points or the output).
  [[nodiscard]] virtual std::size_t memory_bytes() const = 0;

  [[nodiscard]] Real radius() const { return radius_; }
  [[nodiscard]] std::span<const Vec3<Real>> points() const { return points_; }

 protected:
  // The hooks a backend implements; the public calls above check their input and the answer's
  // size once, then call these, so no caller can skip a check.
  virtual void do_build() = 0;  // points_ and radius_ are set and valid
  virtual void do_query_all(Csr& out) const = 0;
  // Default: filters do_query_all(). `threshold` is valid and the answer's size checked.
  virtual void do_query_pairs(Real threshold, std::vector<PointPair>& out) const;
  // Default: every query point against every indexed point (exact, O(queries · n)).
  virtual void do_query_points(std::span<const Vec3<Real>> queries, Csr& out) const;

  std::span<const Vec3<Real>> points_;
  Real radius_ = 0;

 private:
  void check_answer_size(double estimate) const;  // throws when estimate exceeds kMaxEntries
};

// The backends, in the order `softlab list` shows them: {name, one-line doc, factories}. Adding
// a backend is its file pair and one line of this table (neighbors/backends.cpp); a program of
// its own adds one with RegisterBackend.
using BackendInfo = FactoryEntry<NeighborSearch, BackendOptions>;
[[nodiscard]] const FactoryTable<BackendInfo>& backends();
// Adds a backend to the table (before main: see RegisterBackend); returns the stored entry.
const BackendInfo& add_backend(const BackendInfo& entry);

// Registers Backend<Real> (a NeighborSearch<Real> constructible from BackendOptions or from
// nothing) for float and double when constructed. At namespace scope in a program's own source:
//   static const softlab::neighbors::RegisterBackend<MyGrid> my_grid("my_grid", "one line");
// and every reader of the table sees it: scenes (backend = "my_grid"), --set, the CLI, sweeps.
// The name and doc must outlive the program (string literals).
template <template <class> class Backend>
struct RegisterBackend {
  RegisterBackend(std::string_view name, std::string_view doc) {
    add_backend(entry<NeighborSearch, BackendOptions, Backend>(name, doc));
  }
};

// The backend called `name`; throws InputError naming the known ones for an unknown name.
[[nodiscard]] const BackendInfo& find_backend(std::string_view name);
// A backend chosen by name (a scene's `backend`): looked up once, where the name comes in.
using BackendChoice = Chosen<BackendInfo, &find_backend>;

// Creates a backend by name (find_backend's error for an unknown one).
template <class Real>
[[nodiscard]] std::unique_ptr<NeighborSearch<Real>> make_neighbor_search(std::string_view name,
                                                                         const BackendOptions& options = {});

// The squared-distance test every backend uses, so ties round identically everywhere.
template <class Real>
[[nodiscard]] inline Real distance2(const Vec3<Real>& a, const Vec3<Real>& b) {
  const Real dx = a.x() - b.x(), dy = a.y() - b.y(), dz = a.z() - b.z();
  return dx * dx + dy * dy + dz * dz;
}

}  // namespace softlab::neighbors
