// SPDX-License-Identifier: MIT
// One soft body: its surface mesh (shared topology), its settings (immutable, shared), and its
// per-point state.
// Hot per-point arrays are contiguous Vec3 arrays (structure of arrays by quantity).
#pragma once

#include "neighbors/neighbor_search.hpp"
#include "solver/mesh/mesh.hpp"
#include "solver/mesh/mesh_report.hpp"
#include "solver/model/sph_kernels.hpp"
#include "solver/scene/scene.hpp"

#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace softlab::inline solver {

// What identical bodies share, immutable once built (Jolt's shared soft-body settings): the
// triangles, the edge and incidence lists, and an open mesh's boundary loops. 2,048 space blobs
// of one mesh hold one of these.
struct BodyTopology {
  std::vector<Triangle> triangles;
  MeshTopology mesh;
  // An open mesh's boundary loops, each in the direction its triangles run. The gas pressure
  // closes each one with a fan of triangles (loop[k+1], loop[k], centroid) around the loop's
  // centroid (solver/forces/pressure_force.hpp), so an open head still has a volume.
  std::vector<std::vector<Index>> caps;
  // Each point's springs as signed ends, in point_edges' order: 2e when the point is edge e's
  // first end, 2e + 1 when it is the second (the gather adds or subtracts the spring's force).
  Csr spring_ends;
  // The same ends for the spring kernel's gather, split by side: row 2i holds the springs whose
  // second end is i (their force is subtracted), row 2i + 1 those whose first end it is (added),
  // each as 3e, where spring e's force starts in the kernel's buffer of coordinates, so the
  // gather needs neither a sign nor a multiplication. Edges run from their lower point to their
  // higher and are sorted, so point_edges lists a point's second ends first: the rows keep its
  // order, and with it the order of the sums.
  Csr spring_gather;
  // The user's numbering (the mesh as loaded, unreferenced points dropped): stored point i is the
  // mesh's point user_point[i], stored triangle t its triangle user_triangle[t]. The body is
  // stored renumbered (solver/mesh/point_order.hpp); empty means stored as given.
  std::vector<Index> user_point, user_triangle;

  // The same topology: built from the same triangles, springs, point count and numbering.
  [[nodiscard]] bool same_as(const BodyTopology& o, std::size_t points, std::size_t other_points) const {
    return points == other_points && triangles == o.triangles && mesh.edges == o.mesh.edges &&
           user_point == o.user_point && user_triangle == o.user_triangle;
  }
};

// Builds the shared part of a body from its topology (fills spring_ends).
[[nodiscard]] std::shared_ptr<const BodyTopology> share_topology(std::vector<Triangle> triangles, MeshTopology mesh,
                                                                 std::vector<std::vector<Index>> caps,
                                                                 std::vector<Index> user_point = {},
                                                                 std::vector<Index> user_triangle = {});

// What a body is made of, once built: the scene's settings for it (with the gas constant k
// resolved from the fluid strength), the SPH kernels at its radius and its rest state. Immutable,
// and shared by every body that measures it (the force budget's shadows), as Jolt keeps a soft
// body's shared and creation settings apart from its motion properties: a copy of a body's state
// never copies these field by field.
template <class Real>
struct BodySettings {
  using V3 = Vec3<Real>;
  BodySpec spec;
  SphKernels<Real> sph;                        // at spec.sph_h (eqs. 2.21-2.27)
  neighbors::BackendChoice backend = "brute";  // the SPH neighbour search and its options
  neighbors::BackendOptions search_options;
  std::vector<Real> rest_length;   // per edge, l0_ij of eq. 3.50
  Real point_mass = 0;             // m_i: spec.mass shared equally
  std::vector<Real> rest_density;  // ρ0 of eq. 3.53, per point (see make_soft_body)
  Real rest_volume = 0;            // enclosed volume at rest (open meshes: with their caps)
  // Fluid strength S of the rest shape at spec.sph_k (solver/forces/fluid_strength.hpp); NaN when β = 0.
  double fluid_strength = std::numeric_limits<double>::quiet_NaN();
  std::vector<V3> x0;  // rest positions (the shape-change measure)
  // The mesh as loaded and what was repaired (solver/mesh/mesh_report.hpp), with the SPH
  // neighbours at rest; no points for a body of springs alone.
  MeshReport mesh;
};

template <class Real>
struct SoftBody {
  using V3 = Vec3<Real>;

  // What the body is made of (immutable, shared) and its topology (shared between identical bodies).
  std::shared_ptr<const BodySettings<Real>> settings = std::make_shared<const BodySettings<Real>>();
  std::shared_ptr<const BodyTopology> shape = std::make_shared<const BodyTopology>();

  // State.
  double gas_n = 0;  // the gas amount N of eq. 3.57 now (spec().pressure_n at the start; breathing and lungs change it)
  std::vector<V3> x, v;     // positions, velocities
  std::vector<V3> f;        // forces of the latest evaluation
  std::vector<V3> dv_prev;  // previous step's Δv (Kang/Desbrun 3.70, simplified implicit 3.74)

  // Kernel scratch, overwritten by every force evaluation (so mutable: the force functions take
  // the body as const): each spring's force on its first end, each triangle's doubled area normal.
  mutable std::vector<V3> edge_force, triangle_normal;

  // SPH scratch (filled when β > 0).
  std::unique_ptr<neighbors::NeighborSearch<Real>> search;
  Csr neighbors;
  std::vector<Real> density, pressure;

  [[nodiscard]] const BodySpec& spec() const { return settings->spec; }
  [[nodiscard]] const SphKernels<Real>& sph() const { return settings->sph; }
  [[nodiscard]] const std::vector<Real>& rest_length() const { return settings->rest_length; }
  [[nodiscard]] Real point_mass() const { return settings->point_mass; }
  [[nodiscard]] const std::vector<Real>& rest_density() const { return settings->rest_density; }
  [[nodiscard]] Real rest_volume() const { return settings->rest_volume; }
  [[nodiscard]] double fluid_strength() const { return settings->fluid_strength; }
  [[nodiscard]] const std::vector<V3>& x0() const { return settings->x0; }
  // This body alone with changed settings (a study's variant, a test): a copy of them, changed.
  template <class Change>
  void change_settings(Change&& change) {
    auto copy = std::make_shared<BodySettings<Real>>(*settings);
    change(*copy);
    settings = std::move(copy);
  }

  [[nodiscard]] const MeshTopology& topology() const { return shape->mesh; }
  [[nodiscard]] const std::vector<Triangle>& triangles() const { return shape->triangles; }
  [[nodiscard]] const std::vector<std::vector<Index>>& caps() const { return shape->caps; }
  [[nodiscard]] std::size_t size() const { return x.size(); }
  // Springs at point i (n_i of eqs. 3.70 and 3.74).
  [[nodiscard]] std::size_t springs_at(std::size_t i) const { return topology().point_edges.row_size(i); }

  // Stored point i's number in the user's mesh (BodyTopology::user_point).
  [[nodiscard]] std::size_t user_point(std::size_t i) const {
    return shape->user_point.empty() ? i : shape->user_point[i];
  }
  // Per-point values (positions, velocities, a per-point field) in the user's numbering.
  template <class T>
  [[nodiscard]] std::vector<T> in_user_order(const std::vector<T>& values) const {
    std::vector<T> out(values.size());
    for (std::size_t i = 0; i < values.size(); ++i) out[user_point(i)] = values[i];
    return out;
  }
  // The triangles as the user's mesh lists them, corners in the user's numbering.
  [[nodiscard]] std::vector<Triangle> user_triangles() const {
    const std::vector<Triangle>& tris = triangles();
    std::vector<Triangle> out(tris.size());
    for (std::size_t t = 0; t < tris.size(); ++t) {
      const std::size_t u = shape->user_triangle.empty() ? t : shape->user_triangle[t];
      for (int c = 0; c < 3; ++c) out[u][c] = static_cast<Index>(user_point(tris[t][c]));
    }
    return out;
  }
};

// Lets bodies with the same topology hold one copy of it (World does this for its bodies).
template <class Real>
void share_identical_topologies(std::vector<SoftBody<Real>>& bodies);

}  // namespace softlab::solver
