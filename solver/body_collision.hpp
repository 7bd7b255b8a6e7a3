// Collisions between soft bodies (seed 4.3–4.4, Fig. 4-20): every point of every body goes into
// one array each step, the dynamic collision grid (one AABB over all of them, NP = ∛Nn cells per
// axis) finds the pairs closer than the contact distance, and pairs from different bodies are
// separated. The seed leaves the response open (DESIGN.md "Collision"); ours, per pair (i, j)
// at distance l < d along n̂ = (x_i − x_j)/l, with w_i = m_j / (m_i + m_j):
//   x_i += w_i (d − l) n̂                                   (back to the contact distance)
//   v_i −= w_i (1 + e) min(0, (v_i − v_j)·n̂) n̂             (no approach, restitution e)
// Every point gathers its own corrections from the state before the pass, so the result does
// not depend on the thread count and each pair's momentum changes cancel.
#pragma once

#include "neighbors/neighbor_search.hpp"
#include "solver/soft_body.hpp"

#include <memory>
#include <vector>

namespace softlab {

template <class Real>
class BodyCollision {
 public:
  BodyCollision(double distance, double restitution, std::string_view backend);
  // Resolves contacts between different bodies; returns the number of points in contact.
  std::size_t resolve(std::vector<SoftBody<Real>>& bodies);
  [[nodiscard]] std::size_t last_pairs() const { return pairs_; }

 private:
  Real distance_, restitution_;
  std::unique_ptr<neighbors::NeighborSearch<Real>> search_;
  std::vector<Vec3<Real>> x_, v_, dx_, dv_;
  std::vector<Real> mass_;
  std::vector<Index> body_of_;
  std::vector<std::size_t> first_;
  Csr lists_;
  std::size_t pairs_ = 0;
};

}  // namespace softlab
