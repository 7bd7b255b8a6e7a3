// SPDX-License-Identifier: MIT
// What a mesh is, before it becomes a body: the report printed at load for every body, and the
// repairs a scene may ask for (mesh.weld, mesh.orient). A soft body needs its triangles to share
// edges (the springs between them), to be wound one way (the gas's normals), and, with gas, a
// closed surface (mesh.close_holes caps an open one); the report counts what is not so.
#pragma once

#include "solver/mesh/mesh.hpp"

#include <string>
#include <vector>

namespace softlab::inline solver {

struct MeshReport {
  std::size_t points = 0, edges = 0, triangles = 0;
  double weld_tolerance = 0;          // 1e-7 of the bounding box's diagonal, m
  std::size_t duplicate_points = 0;   // on the grid point of weld_tolerance of a lower-numbered one
  std::size_t welded_edges = 0;       // the edge count once they are merged
  std::size_t components = 0;         // connected through shared points
  std::vector<std::size_t> loops;     // each boundary loop's length, in edges
  std::size_t nonmanifold_edges = 0;  // used by three or more triangles
  std::size_t degenerate_triangles = 0;
  // The fewest triangles to flip so that each component is wound one way, and the first few.
  std::size_t miswound = 0;
  std::vector<std::size_t> first_miswound;
  bool orientable = true;  // false: no flip makes a component consistent (a Möbius band)
  bool closed = false;
  double volume = 0;  // signed, by the divergence theorem (caps not included), m^3
  double mean_edge = 0;
  std::string repairs;  // what mesh.weld, mesh.orient and mesh.close_holes did ("" for nothing)
  // With SPH (β > 0): the neighbours a point has at its radius h at rest.
  bool has_sph = false;
  double sph_h = 0, sph_mean = 0;
  std::size_t sph_max = 0;

  [[nodiscard]] bool unwelded() const { return duplicate_points > 0 && welded_edges != edges; }
};

// SPH neighbours a point at rest beyond these: the report warns with the h that gives about 30,
// and the body builder refuses (the search and the pair forces grow with the square of the count).
inline constexpr double kSphNeighboursWarn = 60, kSphNeighboursRefuse = 500;

// On a surface the neighbour count grows as h²: the h that gives about `want` neighbours.
[[nodiscard]] double sph_h_for(const MeshReport& report, double want);

// Throws InputError for a triangle that names a missing point or repeats a corner.
[[nodiscard]] MeshReport report_mesh(const Mesh& mesh);

// The report as lines for a person ("  points ... edges ..."), each starting with `indent`.
[[nodiscard]] std::string describe(const MeshReport& report, const std::string& indent);

// The first triangles of report.first_miswound, as "12, 40, 41 (and 5 more)".
[[nodiscard]] std::string miswound_list(const MeshReport& report);

// Merges points that round to the same point of a grid of spacing `tolerance` (each into the
// lowest-numbered of its group),
// drops the triangles that collapse and the points no triangle uses. Returns the points merged.
std::size_t weld(Mesh& mesh, double tolerance);

// Flips the fewest triangles of each component so that it is wound one way, then each closed
// component whose volume is negative whole, so that it winds outward. Returns the triangles
// flipped. A component that no flip makes consistent is left as it is (report.orientable).
std::size_t orient(Mesh& mesh);

}  // namespace softlab::solver
