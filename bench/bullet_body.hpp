// SPDX-License-Identifier: MIT
// Bullet 3's btSoftBody as the peer of a softlab body: the same mesh as a pressure soft body
// falling onto a static floor, in a btSoftRigidDynamicsWorld of its own. Used by the peer
// benchmark series (bullet_peer_bench.cpp) and by the cost map (cost_map.cpp).
#pragma once

#include "solver/mesh/mesh.hpp"

#include <memory>
#include <vector>

namespace softlab::bench {

// The material of the peer: Bullet's own parameters, not softlab's (the two engines' answers
// are compared each with its own converged run).
struct BulletMaterial {
  double linear_stiffness = 0.5;  // m_kLST
  double pressure = 20.0;         // kPR
  double friction = 0.4;          // kDF, as the default scene's floor
  double damping = 0.005;         // kDP
};

class BulletSoftSphere {
 public:
  // `mesh` already placed in the world; `mass` in kg.
  BulletSoftSphere(const Mesh& mesh, double mass, const BulletMaterial& material = {});
  ~BulletSoftSphere();
  BulletSoftSphere(const BulletSoftSphere&) = delete;
  BulletSoftSphere& operator=(const BulletSoftSphere&) = delete;

  void step(double dt);  // one fixed step, no substeps
  [[nodiscard]] std::vector<Vec3d> positions() const;
  [[nodiscard]] std::vector<Vec3d> velocities() const;
  [[nodiscard]] const std::vector<Triangle>& triangles() const { return triangles_; }
  // The body's collision margin (Bullet's default, 0.25 m): its points stay at least this far
  // above the floor.
  [[nodiscard]] double margin() const;

 private:
  struct World;
  std::unique_ptr<World> world_;
  std::vector<Triangle> triangles_;
};

}  // namespace softlab::bench
