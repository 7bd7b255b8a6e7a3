// SPDX-License-Identifier: MIT
// Collisions between soft bodies (seed 4.3–4.4, Fig. 4-20). A broad phase first keeps only the
// points that can touch another body: those inside another body's bounding box grown by the
// contact distance (boxes of different bodies overlapping, found by sweep and prune along x).
// Those points go into one array each step, the dynamic collision grid (one AABB over all of
// them, NP = ∛Nn cells per axis) finds the pairs closer than the contact distance, and pairs from
// different bodies are separated. A point of body A within d of a point of body B lies in B's
// grown box and that point in A's, so the broad phase keeps both and loses no pair. The seed
// leaves the response open (docs/design.md "Collision"); ours, per pair (i, j) at distance l < d along
// n̂ = (x_i − x_j)/l, with w_i = m_j / (m_i + m_j):
//   x_i += w_i (d − l) n̂                                   (back to the contact distance)
//   v_i −= w_i (1 + e) min(0, (v_i − v_j)·n̂) n̂             (no approach, restitution e)
// Every point gathers its own corrections from the state before the pass, in the order of its
// partners' global indices (bodies in order, then points), so the result depends neither on the
// thread count nor on which points the broad phase kept, and each pair's momentum changes cancel.
#pragma once

#include "neighbors/neighbor_search.hpp"
#include "solver/model/soft_body.hpp"

#include <memory>
#include <vector>

namespace softlab::inline solver {

template <class Real>
class BodyCollision {
 public:
  BodyCollision(double distance, double restitution, neighbors::BackendChoice backend);
  // Resolves contacts between different bodies; returns the number of points in contact.
  std::size_t resolve(std::vector<SoftBody<Real>>& bodies);

  // Bodies that start in contact are refused (InputError naming the first pair of points of
  // different bodies closer than the contact distance, in the order of bodies, then points):
  // coincident bodies would be pushed apart by up to d/2 every step, forever.
  void check_apart(const std::vector<SoftBody<Real>>& bodies);
  [[nodiscard]] std::size_t last_pairs() const { return pairs_; }
  // Points the latest broad phase kept for the search (those that can touch another body).
  [[nodiscard]] std::size_t last_candidates() const { return x_.size(); }

 private:
  // Fills x_, v_, mass_, body_of_ and point_of_ with the points that can touch another body.
  void broad_phase(const std::vector<SoftBody<Real>>& bodies);
  // Fills lo_, hi_ and each body's partners; returns how far the boxes were grown.
  Real find_partners(const std::vector<SoftBody<Real>>& bodies);

  Real distance_, restitution_;
  std::unique_ptr<neighbors::NeighborSearch<Real>> search_;
  // Per body: its bounding box, its first point in the kept array, and the bodies whose grown
  // boxes overlap its own (partners_[partner_start_[b] .. partner_start_[b + 1])).
  std::vector<Vec3<Real>> lo_, hi_;
  std::vector<std::size_t> first_;
  std::vector<Index> order_, partners_;
  std::vector<std::size_t> partner_start_;
  std::vector<std::pair<Index, Index>> overlaps_;
  // Per kept point (in global order): state before the pass, its body and index in it, and the
  // corrections it gathers.
  std::vector<Vec3<Real>> x_, v_, dx_, dv_;
  std::vector<Real> mass_;
  std::vector<Index> body_of_, point_of_;
  std::vector<std::uint8_t> kept_;  // per point of every body, in global order
  std::vector<std::size_t> all_first_;
  Csr lists_;
  std::size_t pairs_ = 0;
};

}  // namespace softlab::solver
