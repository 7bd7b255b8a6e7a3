// SPDX-License-Identifier: MIT
// The order a body's points and triangles are stored in. The kernels gather each point's springs
// and triangles (solver/spring_force.hpp, solver/forces/pressure_force.hpp), so a point's neighbours in
// the mesh should be its neighbours in memory: a generated icosphere numbers its points level by
// level, and half its springs join points more than 30,000 indices apart at 163,842 points.
//
// Reverse Cuthill–McKee (Cuthill & McKee 1969; George's reversal, 1971) numbers the points
// breadth first from a start, each point's unnumbered neighbours in order of valence, then
// reverses the list. On a closed surface the breadth-first fronts are rings, so every spring
// joins points at most about two rings apart: 769 indices on that icosphere. The triangles are
// then sorted by their lowest corner, so a point's triangles lie together too.
//
// The start is the point highest along the neighbour search's slowest cell axis (y: the cell
// list numbers its cells y slowest, neighbors/cell_list.hpp), an extreme point and so a good
// start. The fronts then sweep the body along y, and after the reversal the numbering runs from
// low y to high y, as the cell order does: each thread's share of the points (the per-point
// passes split the points into contiguous shares) is about the share of the cell-ordered points
// it handles in the search. Were the orders to run different ways, most points would pass to the
// other core and back every step: at 40,962 points on 2 threads that cost 10 % of the step with
// SPH on.
//
// Bodies are stored renumbered (make_soft_body); everything a user sees — frames, the state
// hash — is mapped back to the mesh's own numbering (SoftBody::user_point).
#pragma once

#include "solver/mesh/mesh.hpp"

#include <span>
#include <vector>

namespace softlab::inline solver {

// order[k] = the point numbered k: a permutation of the points given their springs (the
// topology's point_edges and edges). Each connected part is numbered from its point of highest y
// (lowest index on a tie) and parts follow each other in order of their lowest point.
[[nodiscard]] std::vector<Index> reverse_cuthill_mckee(const MeshTopology& topology, std::span<const Vec3d> positions);

// A mesh renumbered: point k of the result is point point_from[k] of the input, and triangle t of
// the result is triangle triangle_from[t] of the input with its corners renumbered (in the same
// cyclic order, so its normal is unchanged). Triangles are sorted by their lowest corner, stably.
struct Renumbered {
  Mesh mesh;
  std::vector<Index> point_from, triangle_from;
};
[[nodiscard]] Renumbered renumber(const Mesh& mesh, std::vector<Index> point_order);

// The largest |a − b| over the springs (a, b): how far apart in memory a spring's ends are.
[[nodiscard]] std::size_t spring_bandwidth(const MeshTopology& topology);

}  // namespace softlab::solver
