// SPDX-License-Identifier: MIT
#include "solver/mesh/mesh.hpp"

#include <algorithm>
#include <cstdio>
#include <limits>
#include <map>
#include <string>

namespace softlab::inline solver {

namespace {

// Builds CSR rows from (row, item) pairs: a counting sort by row, so each row keeps its items in
// the order the pairs list them.
Csr make_csr(std::size_t rows, const std::vector<std::pair<Index, Index>>& pairs) {
  Csr csr;
  csr.offsets.assign(rows + 1, 0);
  for (const auto& [r, item] : pairs) ++csr.offsets[r + 1];
  for (std::size_t r = 0; r < rows; ++r) csr.offsets[r + 1] += csr.offsets[r];
  csr.items.resize(pairs.size());
  std::vector<Index> fill(csr.offsets.begin(), csr.offsets.end() - 1);
  for (const auto& [r, item] : pairs) csr.items[fill[r]++] = item;
  return csr;
}

// The edges (springs) at each point, in edge order.
Csr edge_incidence(std::size_t points, const std::vector<Edge>& edges) {
  std::vector<std::pair<Index, Index>> pe;
  pe.reserve(edges.size() * 2);
  for (std::size_t e = 0; e < edges.size(); ++e) {
    pe.emplace_back(edges[e][0], static_cast<Index>(e));
    pe.emplace_back(edges[e][1], static_cast<Index>(e));
  }
  return make_csr(points, pe);
}

}  // namespace

MeshTopology build_topology(const Mesh& mesh) {
  const std::size_t n = mesh.points.size();
  MeshTopology topo;

  // Directed half-edges (a, b, triangle) sorted by the undirected key give unique edges, the
  // number of triangles on each, and whether the two triangles on an edge traverse it oppositely.
  struct HalfEdge {
    Index lo, hi;
    bool forward;  // a < b in the triangle's winding
  };
  std::vector<HalfEdge> half;
  half.reserve(mesh.triangles.size() * 3);
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const Triangle& tri = mesh.triangles[t];
    for (int c = 0; c < 3; ++c) {
      const Index a = tri[c], b = tri[(c + 1) % 3];
      if (a >= n || b >= n)
        throw InputError("triangle " + std::to_string(t) + " references point " + std::to_string(std::max(a, b)) +
                         " but the mesh has " + std::to_string(n) + " points");
      if (a == b) throw InputError("triangle " + std::to_string(t) + " repeats point " + std::to_string(a));
      half.push_back({std::min(a, b), std::max(a, b), a < b});
    }
  }
  std::sort(half.begin(), half.end(), [](const HalfEdge& x, const HalfEdge& y) {
    return x.lo != y.lo ? x.lo < y.lo : (x.hi != y.hi ? x.hi < y.hi : x.forward < y.forward);
  });
  for (std::size_t s = 0; s < half.size();) {
    std::size_t e = s;
    std::size_t forward = 0;
    while (e < half.size() && half[e].lo == half[s].lo && half[e].hi == half[s].hi) {
      forward += half[e].forward ? 1 : 0;
      ++e;
    }
    const std::size_t uses = e - s;
    topo.edges.push_back({half[s].lo, half[s].hi});
    if (uses == 1) ++topo.boundary_edges;
    if (uses >= 3) ++topo.nonmanifold_edges;
    if (forward > 1 || uses - forward > 1) topo.consistent_winding = false;
    s = e;
  }

  topo.point_edges = edge_incidence(n, topo.edges);

  std::vector<std::pair<Index, Index>> pt;
  pt.reserve(mesh.triangles.size() * 3);
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    for (Index v : mesh.triangles[t]) pt.emplace_back(v, static_cast<Index>(t));
  topo.point_triangles = make_csr(n, pt);
  return topo;
}

std::string orientation_fault(const Mesh& mesh) {
  std::vector<std::pair<Triangle, std::size_t>> sorted;  // corners in order, the triangle
  sorted.reserve(mesh.triangles.size());
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    Triangle c = mesh.triangles[t];
    std::sort(c.begin(), c.end());
    sorted.emplace_back(c, t);
  }
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t k = 1; k < sorted.size(); ++k)
    if (sorted[k].first == sorted[k - 1].first)
      return "triangle " + std::to_string(sorted[k].second) + " repeats the corners of triangle " +
             std::to_string(sorted[k - 1].second) + " (a duplicated face; remove it)";
  std::vector<Index> order(mesh.points.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<Index>(i);
  const auto less = [&](Index a, Index b) {
    const Vec3d &p = mesh.points[a], &q = mesh.points[b];
    return p.x() != q.x() ? p.x() < q.x() : p.y() != q.y() ? p.y() < q.y() : p.z() != q.z() ? p.z() < q.z() : a < b;
  };
  std::sort(order.begin(), order.end(), less);
  std::size_t same = 0;
  Index first_a = 0, first_b = 0;
  for (std::size_t k = 1; k < order.size(); ++k)
    if (mesh.points[order[k]] == mesh.points[order[k - 1]] && same++ == 0) first_a = order[k - 1], first_b = order[k];
  if (same > 0) {
    const Vec3d& p = mesh.points[first_a];
    char where[96];
    std::snprintf(where, sizeof where, "(%.9g, %.9g, %.9g)", p.x(), p.y(), p.z());
    return std::to_string(same) + " point(s) coincide with others, the first points " + std::to_string(first_a) +
           " and " + std::to_string(first_b) + " at " + where +
           ": the mesh is not welded (its triangles share no edges there); merge them";
  }
  std::vector<std::pair<Edge, std::size_t>> directed;  // each triangle's edges, as they run
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) directed.push_back({{mesh.triangles[t][k], mesh.triangles[t][(k + 1) % 3]}, t});
  std::sort(directed.begin(), directed.end());
  for (std::size_t k = 1; k < directed.size(); ++k)
    if (directed[k].first == directed[k - 1].first)
      return "triangles " + std::to_string(directed[k - 1].second) + " and " + std::to_string(directed[k].second) +
             " both run along edge " + std::to_string(directed[k].first[0]) + " -> " +
             std::to_string(directed[k].first[1]) + " (flip one of them)";
  return {};
}

MeshTopology spring_topology(std::size_t n, std::vector<Edge> edges) {
  for (Edge& e : edges) {
    if (e[0] >= n || e[1] >= n || e[0] == e[1])
      throw InputError("spring (" + std::to_string(e[0]) + ", " + std::to_string(e[1]) +
                       ") is not between two distinct points of " + std::to_string(n));
    if (e[0] > e[1]) std::swap(e[0], e[1]);
  }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  MeshTopology topo;
  topo.edges = std::move(edges);
  topo.point_edges = edge_incidence(n, topo.edges);
  topo.point_triangles = make_csr(n, {});
  topo.boundary_edges = topo.edges.size();  // no triangles: not a closed surface
  return topo;
}

double signed_volume(const Mesh& mesh) {
  double v = 0.0;
  for (const Triangle& t : mesh.triangles) v += mesh.points[t[0]].dot(mesh.points[t[1]].cross(mesh.points[t[2]]));
  return v / 6.0;
}

Aabb bounds(const std::vector<Vec3d>& points) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  Aabb box{Vec3d::Constant(inf), Vec3d::Constant(-inf)};
  for (const Vec3d& p : points) {
    box.lo = box.lo.cwiseMin(p);
    box.hi = box.hi.cwiseMax(p);
  }
  return box;
}

std::vector<std::vector<Index>> boundary_loops(const Mesh& mesh) {
  // A boundary edge is a directed edge whose reverse no triangle has.
  std::map<std::pair<Index, Index>, int> directed;
  for (const Triangle& t : mesh.triangles)
    for (int c = 0; c < 3; ++c) ++directed[{t[c], t[(c + 1) % 3]}];
  std::map<Index, Index> next;
  for (const auto& [e, count] : directed)
    if (!directed.contains({e.second, e.first})) next[e.first] = e.second;
  std::vector<std::vector<Index>> loops;
  while (!next.empty()) {
    std::vector<Index> loop;
    Index v = next.begin()->first;
    while (next.contains(v)) {
      loop.push_back(v);
      const Index w = next[v];
      next.erase(v);
      v = w;
    }
    loops.push_back(std::move(loop));
  }
  return loops;
}

std::size_t remove_unreferenced_points(Mesh& mesh) {
  constexpr Index unused = std::numeric_limits<Index>::max();
  std::vector<Index> remap(mesh.points.size(), unused);
  for (const Triangle& t : mesh.triangles)
    for (Index v : t) remap[v] = 0;
  Index next = 0;
  std::vector<Vec3d> kept;
  for (std::size_t i = 0; i < mesh.points.size(); ++i)
    if (remap[i] != unused) {
      remap[i] = next++;
      kept.push_back(mesh.points[i]);
    }
  const std::size_t removed = mesh.points.size() - kept.size();
  mesh.points = std::move(kept);
  for (Triangle& t : mesh.triangles)
    for (Index& v : t) v = remap[v];
  return removed;
}

void translate(Mesh& mesh, const Vec3d& offset) {
  for (Vec3d& p : mesh.points) p += offset;
}

void scale(Mesh& mesh, double factor) {
  for (Vec3d& p : mesh.points) p *= factor;
}

}  // namespace softlab::solver
