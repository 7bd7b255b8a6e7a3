// SPDX-License-Identifier: MIT
#include "solver/mesh/point_order.hpp"

#include "core/errors.hpp"
#include "neighbors/cell_list.hpp"

#include <algorithm>
#include <stdexcept>

namespace softlab::inline solver {

std::vector<Index> reverse_cuthill_mckee(const MeshTopology& topology, std::span<const Vec3d> positions) {
  const Csr& pe = topology.point_edges;
  const std::size_t points = positions.size();
  if (pe.rows() != points) throw InternalError("reverse_cuthill_mckee: topology and point count differ");
  constexpr int sweep = neighbors::kSlowestCellAxis;
  const auto valence = [&](Index i) { return pe.row_size(i); };
  const auto other_end = [&](Index i, Index e) {
    const Edge& ab = topology.edges[e];
    return ab[0] == i ? ab[1] : ab[0];
  };
  std::vector<Index> order;
  order.reserve(points);
  std::vector<char> numbered(points, 0);
  std::vector<Index> next;  // one point's unnumbered neighbours
  for (Index first = 0; first < points; ++first) {
    if (numbered[first]) continue;
    // This part's points, breadth first from `first`, to find its start: its highest point along y.
    const std::size_t part = order.size();
    numbered[first] = 1;
    order.push_back(first);
    for (std::size_t k = part; k < order.size(); ++k)
      for (Index e : pe.row(order[k]))
        if (const Index j = other_end(order[k], e); !numbered[j]) {
          numbered[j] = 1;
          order.push_back(j);
        }
    Index start = first;
    for (std::size_t k = part; k < order.size(); ++k)
      if (const Index i = order[k]; positions[i][sweep] > positions[start][sweep] ||
                                    (positions[i][sweep] == positions[start][sweep] && i < start))
        start = i;
    // Cuthill–McKee from the start: neighbours in order of valence, then of index.
    for (std::size_t k = part; k < order.size(); ++k) numbered[order[k]] = 0;
    order.resize(part);
    numbered[start] = 1;
    order.push_back(start);
    for (std::size_t k = part; k < order.size(); ++k) {
      const Index i = order[k];
      next.clear();
      for (Index e : pe.row(i))
        if (const Index j = other_end(i, e); !numbered[j]) {
          numbered[j] = 1;
          next.push_back(j);
        }
      std::sort(next.begin(), next.end(),
                [&](Index a, Index b) { return valence(a) != valence(b) ? valence(a) < valence(b) : a < b; });
      order.insert(order.end(), next.begin(), next.end());
    }
  }
  std::reverse(order.begin(), order.end());
  return order;
}

Renumbered renumber(const Mesh& mesh, std::vector<Index> point_order) {
  const std::size_t n = mesh.points.size();
  if (point_order.size() != n) throw InternalError("renumber: the order does not list every point");
  std::vector<Index> new_index(n, static_cast<Index>(n));
  for (std::size_t k = 0; k < n; ++k) {
    if (point_order[k] >= n || new_index[point_order[k]] != n)
      throw InternalError("renumber: the order is not a permutation");
    new_index[point_order[k]] = static_cast<Index>(k);
  }
  Renumbered r;
  r.mesh.points.resize(n);
  for (std::size_t k = 0; k < n; ++k) r.mesh.points[k] = mesh.points[point_order[k]];
  const std::size_t nt = mesh.triangles.size();
  std::vector<Triangle> relabelled(nt);
  std::vector<Index> lowest(nt);
  for (std::size_t t = 0; t < nt; ++t) {
    for (int c = 0; c < 3; ++c) relabelled[t][c] = new_index[mesh.triangles[t][c]];
    lowest[t] = std::min({relabelled[t][0], relabelled[t][1], relabelled[t][2]});
  }
  r.triangle_from.resize(nt);
  for (std::size_t t = 0; t < nt; ++t) r.triangle_from[t] = static_cast<Index>(t);
  std::stable_sort(r.triangle_from.begin(), r.triangle_from.end(),
                   [&](Index a, Index b) { return lowest[a] < lowest[b]; });
  r.mesh.triangles.resize(nt);
  for (std::size_t t = 0; t < nt; ++t) r.mesh.triangles[t] = relabelled[r.triangle_from[t]];
  r.point_from = std::move(point_order);
  return r;
}

std::size_t spring_bandwidth(const MeshTopology& topology) {
  std::size_t widest = 0;
  for (const Edge& e : topology.edges) widest = std::max<std::size_t>(widest, e[1] - e[0]);
  return widest;
}

}  // namespace softlab::solver
