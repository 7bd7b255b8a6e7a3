// SPDX-License-Identifier: MIT
#include "solver/mesh/mesh_report.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <numeric>

namespace softlab::inline solver {

namespace {

struct Union {
  std::vector<Index> parent;
  explicit Union(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), Index(0)); }
  Index find(Index a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  }
  void unite(Index a, Index b) {
    a = find(a), b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);  // the lowest number represents its group
  }
};

double diagonal(const Mesh& mesh) {
  if (mesh.points.empty()) return 0;
  const Aabb box = bounds(mesh.points);
  return (box.hi - box.lo).norm();
}

// Each point's representative among those that round to the same point of a grid of spacing
// `tolerance` (itself when none; exact equality when the tolerance is 0): the points sorted by
// their grid point, so that a run of equal ones is a group. O(n log n) whatever the input: a
// window along one axis was quadratic on a mesh flat across that axis, and on one of coincident
// points. Two points a hair apart across a grid line are not merged: the grid is 1e-7 of the
// mesh's size, and an unwelded file repeats its coordinates bit for bit.
std::vector<Index> coincident(const Mesh& mesh, double tolerance) {
  struct Key {
    std::array<double, 3> at;
    Index point;
    bool operator<(const Key& o) const { return at != o.at ? at < o.at : point < o.point; }
  };
  std::vector<Key> keys(mesh.points.size());
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const Vec3d& p = mesh.points[i];
    keys[i].point = static_cast<Index>(i);
    for (int a = 0; a < 3; ++a) keys[i].at[a] = tolerance > 0 ? std::round(p[a] / tolerance) : p[a];
  }
  std::sort(keys.begin(), keys.end());
  std::vector<Index> rep(mesh.points.size());
  for (std::size_t k = 0; k < keys.size(); ++k)
    rep[keys[k].point] = k > 0 && keys[k].at == keys[k - 1].at ? rep[keys[k - 1].point] : keys[k].point;
  return rep;
}

std::size_t unique_edges(const std::vector<Triangle>& triangles, const std::vector<Index>& rep) {
  std::vector<Edge> edges;
  for (const Triangle& t : triangles)
    for (int c = 0; c < 3; ++c) {
      const Index a = rep[t[c]], b = rep[t[(c + 1) % 3]];
      if (a != b) edges.push_back({std::min(a, b), std::max(a, b)});
    }
  std::sort(edges.begin(), edges.end());
  return static_cast<std::size_t>(std::unique(edges.begin(), edges.end()) - edges.begin());
}

// Triangles across each edge that exactly two share: whether they run along it the same way
// (then one of them is wound the other way round). A triangle has three edges, so at most three
// such neighbours. Also marks the triangles at a boundary edge, and counts the edges.
struct Across {
  std::size_t other;
  bool same;
};
struct Neighbours {
  std::vector<std::array<Across, 3>> of;
  std::vector<std::uint8_t> count;  // of's entries in use, per triangle
  std::vector<char> at_boundary;
  std::size_t edges = 0, boundary = 0, nonmanifold = 0;
  double length = 0;  // of every edge, summed
};

Neighbours neighbours(const Mesh& mesh) {
  struct Half {
    Index hi;
    std::size_t triangle;
    bool forward;
  };
  // Each triangle's edges bucketed by their lower point (a counting sort), then by the higher.
  const std::size_t n_points = mesh.points.size(), n_tri = mesh.triangles.size();
  std::vector<std::size_t> start(n_points + 1, 0);
  for (const Triangle& t : mesh.triangles)
    for (int c = 0; c < 3; ++c) ++start[std::min(t[c], t[(c + 1) % 3]) + 1];
  for (std::size_t i = 0; i < n_points; ++i) start[i + 1] += start[i];
  std::vector<Half> half(3 * n_tri);
  std::vector<std::size_t> fill(start.begin(), start.end() - 1);
  for (std::size_t t = 0; t < n_tri; ++t)
    for (int c = 0; c < 3; ++c) {
      const Index a = mesh.triangles[t][c], b = mesh.triangles[t][(c + 1) % 3];
      half[fill[std::min(a, b)]++] = {std::max(a, b), t, a < b};
    }
  Neighbours n{std::vector<std::array<Across, 3>>(n_tri), std::vector<std::uint8_t>(n_tri, 0),
               std::vector<char>(n_tri, 0)};
  for (std::size_t lo = 0; lo < n_points; ++lo) {
    const auto first = half.begin() + static_cast<std::ptrdiff_t>(start[lo]);
    const auto last = half.begin() + static_cast<std::ptrdiff_t>(start[lo + 1]);
    for (auto i = first + (first != last); i < last; ++i)  // a few per point: insertion sort by hi
      for (auto j = i; j != first && (j - 1)->hi > j->hi; --j) std::iter_swap(j, j - 1);
    for (auto s = first, e = first; s != last; s = e) {
      while (e != last && e->hi == s->hi) ++e;
      const auto uses = e - s;
      ++n.edges;
      n.length += (mesh.points[s->hi] - mesh.points[lo]).norm();
      n.nonmanifold += uses >= 3 ? 1 : 0;
      n.boundary += uses == 1 ? 1 : 0;
      if (uses == 1) n.at_boundary[s->triangle] = 1;
      if (uses != 2) continue;
      const bool same = s->forward == (s + 1)->forward;
      n.of[s->triangle][n.count[s->triangle]++] = {(s + 1)->triangle, same};
      n.of[(s + 1)->triangle][n.count[(s + 1)->triangle]++] = {s->triangle, same};
    }
  }
  return n;
}

// Which triangles to flip so that each set connected across shared edges is wound one way: the
// smaller side of each. Also each set's members, for the outward pass.
struct Orientation {
  std::vector<char> flip;
  std::vector<std::vector<std::size_t>> sets;
  bool orientable = true;
};

Orientation orientation(const Mesh& mesh, const Neighbours& n) {
  Orientation o{std::vector<char>(mesh.triangles.size(), 0), {}, true};
  std::vector<signed char> state(mesh.triangles.size(), -1);
  for (std::size_t seed = 0; seed < mesh.triangles.size(); ++seed) {
    if (state[seed] >= 0) continue;
    std::vector<std::size_t> set{seed};
    state[seed] = 0;
    for (std::size_t k = 0; k < set.size(); ++k)
      for (std::size_t m = 0; m < n.count[set[k]]; ++m) {
        const auto [u, same] = n.of[set[k]][m];
        const signed char want = static_cast<signed char>(state[set[k]] ^ (same ? 1 : 0));
        if (state[u] < 0) {
          state[u] = want;
          set.push_back(u);
        } else if (state[u] != want) {
          o.orientable = false;
        }
      }
    std::size_t ones = 0;
    for (std::size_t t : set) ones += static_cast<std::size_t>(state[t]);
    const bool invert = 2 * ones > set.size();
    for (std::size_t t : set) o.flip[t] = static_cast<char>(invert ? 1 - state[t] : state[t]);
    o.sets.push_back(std::move(set));
  }
  return o;
}

}  // namespace

MeshReport report_mesh(const Mesh& mesh) {
  for (const Triangle& t : mesh.triangles)  // build_topology says what is wrong with a triangle
    if (t[0] >= mesh.points.size() || t[1] >= mesh.points.size() || t[2] >= mesh.points.size() || t[0] == t[1] ||
        t[1] == t[2] || t[0] == t[2])
      (void)build_topology(mesh);
  const Neighbours n = neighbours(mesh);
  MeshReport r;
  r.points = mesh.points.size();
  r.edges = n.edges;
  r.triangles = mesh.triangles.size();
  const double diag = diagonal(mesh);
  r.weld_tolerance = 1e-7 * diag;
  const std::vector<Index> rep = coincident(mesh, r.weld_tolerance);
  for (std::size_t i = 0; i < rep.size(); ++i) r.duplicate_points += rep[i] != i ? 1 : 0;
  r.welded_edges = r.duplicate_points ? unique_edges(mesh.triangles, rep) : r.edges;
  Union parts(mesh.points.size());
  for (const Triangle& t : mesh.triangles) parts.unite(t[0], t[1]), parts.unite(t[1], t[2]);
  for (std::size_t i = 0; i < mesh.points.size(); ++i) r.components += parts.find(static_cast<Index>(i)) == i ? 1 : 0;
  if (n.boundary > 0)
    for (const auto& loop : boundary_loops(mesh)) r.loops.push_back(loop.size());
  r.nonmanifold_edges = n.nonmanifold;
  for (const Triangle& t : mesh.triangles) {
    const Vec3d& a = mesh.points[t[0]];
    if ((mesh.points[t[1]] - a).cross(mesh.points[t[2]] - a).norm() <= 1e-14 * diag * diag) ++r.degenerate_triangles;
  }
  const Orientation o = orientation(mesh, n);
  r.orientable = o.orientable;
  for (std::size_t t = 0; t < o.flip.size(); ++t)
    if (o.flip[t] && r.miswound++ < 8) r.first_miswound.push_back(t);
  r.closed = n.boundary == 0 && n.nonmanifold == 0 && !mesh.triangles.empty();
  r.volume = signed_volume(mesh);
  r.mean_edge = r.edges ? n.length / static_cast<double>(r.edges) : 0;
  return r;
}

std::string miswound_list(const MeshReport& r) {
  std::string out;
  for (std::size_t t : r.first_miswound) out += (out.empty() ? "" : ", ") + std::to_string(t);
  if (r.miswound > r.first_miswound.size())
    out += " (and " + std::to_string(r.miswound - r.first_miswound.size()) + " more)";
  return out;
}

double sph_h_for(const MeshReport& r, double want) {
  return r.sph_mean > 0 ? r.sph_h * std::sqrt(want / r.sph_mean) : r.sph_h;
}

std::string describe(const MeshReport& r, const std::string& indent) {
  char line[256];
  std::string out;
  std::snprintf(line, sizeof line, "%s%zu points, %zu edges, %zu triangles; %zu component(s); mean edge %.4g m\n",
                indent.c_str(), r.points, r.edges, r.triangles, r.components, r.mean_edge);
  out += line;
  std::string shape = r.closed ? "closed" : "open";
  if (!r.loops.empty()) {
    std::size_t edges = 0;
    for (std::size_t n : r.loops) edges += n;
    shape += ", " + std::to_string(r.loops.size()) + " boundary loop(s) of " + std::to_string(edges) + " edges";
  }
  std::snprintf(line, sizeof line, "%s%s; volume %.6g m^3; %zu non-manifold edge(s), %zu degenerate triangle(s)\n",
                indent.c_str(), shape.c_str(), r.volume, r.nonmanifold_edges, r.degenerate_triangles);
  out += line;
  out += indent + std::to_string(r.duplicate_points) + " duplicate point(s)" +
         (r.unwelded() ? " (welded: " + std::to_string(r.welded_edges) + " edges)" : "") + "; " +
         (r.miswound ? std::to_string(r.miswound) + " triangle(s) wound against their neighbours: " + miswound_list(r)
                     : std::string(r.orientable ? "wound one way" : "not orientable")) +
         "\n";
  if (r.has_sph) {
    std::snprintf(line, sizeof line, "%sSPH at h = %.4g m: %.1f neighbours a point on average, %zu at most\n",
                  indent.c_str(), r.sph_h, r.sph_mean, r.sph_max);
    out += line;
    if (r.sph_mean > kSphNeighboursWarn) {
      std::snprintf(line, sizeof line,
                    "%swarning: more than %.0f SPH neighbours a point cost time for little accuracy; h = %.3g m "
                    "gives about 30\n",
                    indent.c_str(), kSphNeighboursWarn, sph_h_for(r, 30));
      out += line;
    }
  }
  if (!r.repairs.empty()) out += indent + "repaired: " + r.repairs + "\n";
  return out;
}

std::size_t weld(Mesh& mesh, double tolerance) {
  const std::vector<Index> rep = coincident(mesh, tolerance);
  std::size_t merged = 0;
  for (std::size_t i = 0; i < rep.size(); ++i) merged += rep[i] != i ? 1 : 0;
  if (!merged) return 0;
  std::vector<Triangle> kept;
  for (Triangle t : mesh.triangles) {
    for (Index& v : t) v = rep[v];
    if (t[0] != t[1] && t[1] != t[2] && t[0] != t[2]) kept.push_back(t);
  }
  mesh.triangles = std::move(kept);
  remove_unreferenced_points(mesh);
  return merged;
}

std::size_t orient(Mesh& mesh) {
  const Neighbours n = neighbours(mesh);
  const Orientation o = orientation(mesh, n);
  if (!o.orientable) return 0;
  std::size_t flipped = 0;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    if (o.flip[t]) std::swap(mesh.triangles[t][1], mesh.triangles[t][2]), ++flipped;
  for (const std::vector<std::size_t>& set : o.sets) {  // each closed set outward
    double volume = 0;
    bool open = false;
    for (std::size_t t : set) {
      const Triangle& c = mesh.triangles[t];
      volume += mesh.points[c[0]].dot(mesh.points[c[1]].cross(mesh.points[c[2]]));
      open = open || n.at_boundary[t];
    }
    if (open || volume >= 0) continue;
    for (std::size_t t : set) std::swap(mesh.triangles[t][1], mesh.triangles[t][2]);
    flipped += set.size();
  }
  return flipped;
}

}  // namespace softlab::solver
