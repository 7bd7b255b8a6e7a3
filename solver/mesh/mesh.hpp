// SPDX-License-Identifier: MIT
// The triangle-mesh model of a soft body's surface: points, triangles, the unique edges that
// become springs, and per-point incidence in CSR form.
#pragma once

#include "core/types.hpp"

#include <array>
#include <string>
#include <vector>

namespace softlab::inline solver {

using Triangle = std::array<Index, 3>;
using Edge = std::array<Index, 2>;  // always edge[0] < edge[1]

struct Mesh {
  std::vector<Vec3d> points;
  std::vector<Triangle> triangles;
};

// Derived connectivity. Edges are unique, sorted lexicographically; point_edges[i] lists the
// indices (into edges) of the springs at point i, point_triangles[i] the triangles at i.
struct MeshTopology {
  std::vector<Edge> edges;
  Csr point_edges;
  Csr point_triangles;
  std::size_t boundary_edges = 0;     // edges used by exactly one triangle
  std::size_t nonmanifold_edges = 0;  // edges used by three or more triangles
  bool consistent_winding = true;     // no directed edge appears twice

  [[nodiscard]] bool closed() const { return boundary_edges == 0 && nonmanifold_edges == 0; }
};

// Throws InputError when a triangle references a missing point or repeats a corner.
[[nodiscard]] MeshTopology build_topology(const Mesh& mesh);

// Topology of a spring network without triangles (chains, pairs, lattices): `edges` are made
// unique with lower index first. Throws InputError for an out-of-range or self edge.
[[nodiscard]] MeshTopology spring_topology(std::size_t points, std::vector<Edge> edges);

// Why a mesh's triangles cannot be wound one way, or enclose no volume, in the order a user fixes
// them: a triangle that repeats another's corners, points that coincide (an unwelded mesh), or
// the first edge two triangles run along the same way. Indices count from 0. Empty: none.
[[nodiscard]] std::string orientation_fault(const Mesh& mesh);

// Signed volume by the divergence theorem: positive when a closed mesh's winding is outward.
[[nodiscard]] double signed_volume(const Mesh& mesh);

// Axis-aligned bounds.
struct Aabb {
  Vec3d lo, hi;
};
[[nodiscard]] Aabb bounds(const std::vector<Vec3d>& points);

// The loops of boundary edges of an open mesh, each as an ordered list of point indices.
[[nodiscard]] std::vector<std::vector<Index>> boundary_loops(const Mesh& mesh);

// Removes points no triangle uses, renumbering the triangles. Returns how many were removed.
std::size_t remove_unreferenced_points(Mesh& mesh);

void translate(Mesh& mesh, const Vec3d& offset);
void scale(Mesh& mesh, double factor);

}  // namespace softlab::solver
