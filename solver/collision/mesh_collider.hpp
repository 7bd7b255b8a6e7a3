// SPDX-License-Identifier: MIT
// A rigid triangle-mesh environment (the wine glass, a rib cage), in one of two modes:
//
//   points     the seed's point-based collision (4.3, Fig. 4-20): the mesh's vertices are the
//              environment points, and a soft point closer than `threshold` to one of them is
//              pushed back to that distance along the line between them. Between sparse
//              vertices there is nothing, so points can slip through a coarse mesh.
//   triangles  exact: the closed mesh is a solid; a soft point inside it is moved to the closest
//              point of its surface. Inside or outside comes from the angle-weighted
//              pseudonormal of the closest feature (Bærentzen & Aanæs 2005), which is exact
//              for a closed, consistently wound mesh.
//
// Triangles answer distance queries from a uniform grid built once (the collider does not
// move): every triangle is entered in each cell its box (grown by the query range) overlaps, so
// a query reads one cell. Vertices are indexed once by the `grid` neighbour-search backend,
// and a body's points find theirs in one query_points() call per step (near_vertices()).
// Distance queries are read-only: any number of threads may run them at once; near_vertices()
// is one call at a time per shape.
#pragma once

#include "solver/mesh/mesh.hpp"
#include "solver/scene/scene.hpp"  // MeshColliderMode

#include "neighbors/neighbor_search.hpp"

#include <memory>
#include <vector>

namespace softlab::inline solver {

template <class Real>
class MeshShape {
 public:
  using V3 = Vec3<Real>;

  // `range`: the largest distance a query must see (threshold for points; for triangles the
  // depth a point can reach inside a wall before it is pushed out). Throws InputError for an
  // open or inconsistently wound mesh in triangles mode.
  MeshShape(const Mesh& mesh, MeshColliderMode mode, double threshold, double range);

  // points mode: the vertices within the threshold of each point, row k for x[k], ascending.
  void near_vertices(std::span<const V3> x, Csr& out) const;

  // points: distance to the nearest vertex minus the threshold (`near`: x's row of
  // near_vertices()); triangles: signed distance to the surface (negative inside; `near` is not
  // used). `normal` gets the direction to push along. Beyond the query range the result is
  // only a positive lower bound, and `normal` is unset.
  [[nodiscard]] Real distance(const V3& x, V3& normal, std::span<const Index> near) const;
  // The same for one point, finding its near vertices itself (tests, tools; not per step).
  [[nodiscard]] Real distance(const V3& x, V3& normal) const;

  // Exact signed distance to the triangles (negative inside the solid), whatever the mode:
  // the measure of points that ended inside a wall. Positive lower bound beyond the range.
  [[nodiscard]] Real surface_distance(const V3& x) const;
  // Depth below which a point counts as inside a wall: a millionth of the mesh's size, so
  // points the exact mode has just put on the surface (to rounding) do not count.
  [[nodiscard]] Real skin() const { return skin_; }

  // How many times the upward ray from x crosses the surface. A point in the open (above
  // a glass, beside it, in its cup) sees 0; inside a wall an odd number; under a wall it
  // passed through (below a glass's bottom, outside its cup wall) an even number ≥ 2.
  [[nodiscard]] int crossings_above(const V3& x) const;

  [[nodiscard]] MeshColliderMode mode() const { return mode_; }
  [[nodiscard]] std::size_t triangle_count() const { return tris_.size(); }

 private:
  struct Tri {
    V3 a, b, c;
    V3 face_normal;       // unit
    V3 edge_normal[3];    // pseudonormals of edges ab, bc, ca
    V3 vertex_normal[3];  // angle-weighted pseudonormals of a, b, c
  };
  struct Grid {
    V3 origin;
    Real cell = 1;
    int n[3] = {1, 1, 1};
    std::vector<Index> offsets, items;
    [[nodiscard]] std::span<const Index> cell_items(const V3& x) const;
  };
  [[nodiscard]] Real signed_to_triangles(const V3& x, V3* normal) const;
  void build_triangles(const Mesh& mesh);
  void build_triangle_grid(const Mesh& mesh, double grow);
  void build_xz_grid(const Mesh& mesh);

  MeshColliderMode mode_;
  Real threshold_, range_, skin_ = 0;
  std::vector<Tri> tris_;
  std::vector<V3> vertices_;
  Grid tri_grid_;
  std::unique_ptr<neighbors::NeighborSearch<Real>> vertex_index_;  // points mode
  // Triangles by their xz shadow, for the upward ray.
  V3 xz_origin_;
  Real xz_cell_ = 1;
  int xz_n_[2] = {1, 1};
  std::vector<Index> xz_offsets_, xz_items_;
};

}  // namespace softlab::solver
