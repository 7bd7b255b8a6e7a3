// SPDX-License-Identifier: MIT
#include "solver/collision/mesh_collider.hpp"

#include "core/errors.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>

namespace softlab::inline solver {

namespace {

enum class Feature { face, edge_ab, edge_bc, edge_ca, vertex_a, vertex_b, vertex_c };

// Closest point of triangle abc to p, and which feature it lies on (Ericson, "Real-Time
// Collision Detection", 5.1.5, by Voronoi regions).
template <class Real>
Vec3<Real> closest_on_triangle(const Vec3<Real>& p, const Vec3<Real>& a, const Vec3<Real>& b, const Vec3<Real>& c,
                               Feature& feature) {
  const Vec3<Real> ab = b - a, ac = c - a, ap = p - a;
  const Real d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return feature = Feature::vertex_a, a;
  const Vec3<Real> bp = p - b;
  const Real d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return feature = Feature::vertex_b, b;
  const Real vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    feature = Feature::edge_ab;
    return a + (d1 / (d1 - d3)) * ab;
  }
  const Vec3<Real> cp = p - c;
  const Real d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return feature = Feature::vertex_c, c;
  const Real vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    feature = Feature::edge_ca;
    return a + (d2 / (d2 - d6)) * ac;
  }
  const Real va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    feature = Feature::edge_bc;
    return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  }
  feature = Feature::face;
  const Real denom = Real(1) / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

double corner_angle(const Vec3d& at, const Vec3d& p, const Vec3d& q) {
  const Vec3d u = (p - at).normalized(), v = (q - at).normalized();
  return std::acos(std::clamp(u.dot(v), -1.0, 1.0));
}

// A uniform grid over `lo`..`hi` with cells of at least `min_cell`, at most `max_cells` per axis.
template <class V3, class Real>
void size_grid(const Vec3d& lo, const Vec3d& hi, double min_cell, int max_cells, V3& origin, Real& cell, int* n,
               int dims) {
  double extent = 0;
  for (int d = 0; d < dims; ++d) extent = std::max(extent, hi[d] - lo[d]);
  const double c = std::max(min_cell, extent / max_cells);
  cell = static_cast<Real>(c);
  for (int d = 0; d < 3; ++d) origin[d] = static_cast<Real>(lo[d]);
  for (int d = 0; d < dims; ++d) n[d] = std::max(1, static_cast<int>(std::ceil((hi[d] - lo[d]) / c)));
}

}  // namespace

template <class Real>
std::span<const Index> MeshShape<Real>::Grid::cell_items(const V3& x) const {
  std::size_t idx = 0;
  for (int d = 2; d >= 0; --d) {
    const Real q = std::floor((x[d] - origin[d]) / cell);
    if (!(q >= 0 && q < Real(n[d]))) return {};
    idx = idx * std::size_t(n[d]) + static_cast<std::size_t>(q);
  }
  return {items.data() + offsets[idx], items.data() + offsets[idx + 1]};
}

namespace {

// Per-cell lists joined into CSR.
void flatten(const std::vector<std::vector<Index>>& lists, std::vector<Index>& offsets, std::vector<Index>& items) {
  offsets.assign(1, 0);
  for (const auto& l : lists) {
    items.insert(items.end(), l.begin(), l.end());
    offsets.push_back(Index(items.size()));
  }
}

void triangle_box(const Mesh& mesh, std::size_t t, Vec3d& lo, Vec3d& hi) {
  const auto& tri = mesh.triangles[t];
  lo = mesh.points[tri[0]].cwiseMin(mesh.points[tri[1]]).cwiseMin(mesh.points[tri[2]]);
  hi = mesh.points[tri[0]].cwiseMax(mesh.points[tri[1]]).cwiseMax(mesh.points[tri[2]]);
}

}  // namespace

template <class Real>
MeshShape<Real>::MeshShape(const Mesh& mesh, MeshColliderMode mode, double threshold, double range)
    : mode_(mode), threshold_(static_cast<Real>(threshold)), range_(static_cast<Real>(range)) {
  if (mesh.triangles.empty()) throw InputError("mesh collider: the mesh has no triangles");
  const MeshTopology topo = build_topology(mesh);
  if (mode == MeshColliderMode::triangles) {
    if (!topo.closed() || !topo.consistent_winding)
      throw InputError("mesh collider: exact (triangles) mode needs a closed, consistently wound mesh (" +
                       std::to_string(topo.boundary_edges) + " boundary edges, " +
                       std::to_string(topo.nonmanifold_edges) + " non-manifold)");
    if (signed_volume(mesh) <= 0)
      throw InputError("mesh collider: the closed mesh is wound inward (negative volume); flip its faces");
  }
  build_triangles(mesh);
  for (const auto& p : mesh.points) vertices_.push_back(p.cast<Real>());
  const Aabb box = bounds(mesh.points);
  skin_ = static_cast<Real>(1e-6 * (box.hi - box.lo).norm());
  build_triangle_grid(mesh, std::max(range, threshold));
  if (mode == MeshColliderMode::points) {
    vertex_index_ = neighbors::make_neighbor_search<Real>("grid");
    vertex_index_->build(vertices_, threshold_);
  }
  build_xz_grid(mesh);
}

// The triangles with their pseudonormals, computed in double: faces, edges (sum of the two
// faces), vertices (angle-weighted).
template <class Real>
void MeshShape<Real>::build_triangles(const Mesh& mesh) {
  const std::size_t nt = mesh.triangles.size();
  std::vector<Vec3d> face_n(nt);
  std::vector<Vec3d> vertex_n(mesh.points.size(), Vec3d::Zero());
  std::map<std::pair<Index, Index>, Vec3d> edge_n;
  for (std::size_t t = 0; t < nt; ++t) {
    const auto& tri = mesh.triangles[t];
    const Vec3d &a = mesh.points[tri[0]], &b = mesh.points[tri[1]], &c = mesh.points[tri[2]];
    const Vec3d n = (b - a).cross(c - a);
    face_n[t] = n.norm() > 0 ? Vec3d(n.normalized()) : Vec3d::Zero();
    vertex_n[tri[0]] += corner_angle(a, b, c) * face_n[t];
    vertex_n[tri[1]] += corner_angle(b, c, a) * face_n[t];
    vertex_n[tri[2]] += corner_angle(c, a, b) * face_n[t];
    for (int k = 0; k < 3; ++k) {  // try_emplace: map::operator[] would leave an Eigen vector uninitialised
      const Index i = tri[k], j = tri[(k + 1) % 3];
      edge_n.try_emplace({std::min(i, j), std::max(i, j)}, Vec3d::Zero()).first->second += face_n[t];
    }
  }
  const auto unit = [](const Vec3d& v) { return Vec3<Real>((v.norm() > 0 ? Vec3d(v.normalized()) : v).cast<Real>()); };
  tris_.resize(nt);
  for (std::size_t t = 0; t < nt; ++t) {
    const auto& tri = mesh.triangles[t];
    Tri& T = tris_[t];
    T.a = mesh.points[tri[0]].cast<Real>();
    T.b = mesh.points[tri[1]].cast<Real>();
    T.c = mesh.points[tri[2]].cast<Real>();
    T.face_normal = unit(face_n[t]);
    for (int k = 0; k < 3; ++k) {
      const Index i = tri[k], j = tri[(k + 1) % 3];
      T.edge_normal[k] = unit(edge_n.at({std::min(i, j), std::max(i, j)}));
      T.vertex_normal[k] = unit(vertex_n[tri[k]]);
    }
  }
}

// The distance query grid: each triangle goes into every cell its box, grown by `grow`, overlaps.
template <class Real>
void MeshShape<Real>::build_triangle_grid(const Mesh& mesh, double grow) {
  const Aabb box = bounds(mesh.points);
  Grid& g = tri_grid_;
  const Vec3d lo = box.lo - Vec3d::Constant(grow), hi = box.hi + Vec3d::Constant(grow);
  size_grid(lo, hi, grow / 2, 64, g.origin, g.cell, g.n, 3);
  std::vector<std::vector<Index>> lists(std::size_t(g.n[0]) * g.n[1] * g.n[2]);
  for (std::size_t e = 0; e < mesh.triangles.size(); ++e) {
    Vec3d elo, ehi;
    triangle_box(mesh, e, elo, ehi);
    int c0[3], c1[3];
    for (int d = 0; d < 3; ++d) {
      c0[d] = std::clamp(int(std::floor((elo[d] - grow - g.origin[d]) / g.cell)), 0, g.n[d] - 1);
      c1[d] = std::clamp(int(std::floor((ehi[d] + grow - g.origin[d]) / g.cell)), 0, g.n[d] - 1);
    }
    for (int z = c0[2]; z <= c1[2]; ++z)
      for (int y = c0[1]; y <= c1[1]; ++y)
        for (int x = c0[0]; x <= c1[0]; ++x) lists[(std::size_t(z) * g.n[1] + y) * g.n[0] + x].push_back(Index(e));
  }
  flatten(lists, g.offsets, g.items);
}

// Triangles by their shadow on the xz plane, for the upward ray.
template <class Real>
void MeshShape<Real>::build_xz_grid(const Mesh& mesh) {
  const Aabb box = bounds(mesh.points);
  double extent = std::max(box.hi.x() - box.lo.x(), box.hi.z() - box.lo.z());
  xz_cell_ = static_cast<Real>(std::max(extent / 32, 1e-9));
  xz_origin_ = box.lo.cast<Real>();
  xz_n_[0] = std::max(1, int(std::ceil((box.hi.x() - box.lo.x()) / xz_cell_)) + 1);
  xz_n_[1] = std::max(1, int(std::ceil((box.hi.z() - box.lo.z()) / xz_cell_)) + 1);
  std::vector<std::vector<Index>> lists(static_cast<std::size_t>(xz_n_[0]) * static_cast<std::size_t>(xz_n_[1]));
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    Vec3d lo, hi;
    triangle_box(mesh, t, lo, hi);
    const int x0 = std::clamp(int((lo.x() - box.lo.x()) / xz_cell_), 0, xz_n_[0] - 1);
    const int x1 = std::clamp(int((hi.x() - box.lo.x()) / xz_cell_), 0, xz_n_[0] - 1);
    const int z0 = std::clamp(int((lo.z() - box.lo.z()) / xz_cell_), 0, xz_n_[1] - 1);
    const int z1 = std::clamp(int((hi.z() - box.lo.z()) / xz_cell_), 0, xz_n_[1] - 1);
    for (int z = z0; z <= z1; ++z)
      for (int x = x0; x <= x1; ++x) lists[std::size_t(z) * xz_n_[0] + x].push_back(Index(t));
  }
  flatten(lists, xz_offsets_, xz_items_);
}

template <class Real>
Real MeshShape<Real>::signed_to_triangles(const V3& x, V3* normal) const {
  Real best = std::numeric_limits<Real>::infinity();
  V3 best_p = V3::Zero(), best_n = V3::Zero();
  for (Index t : tri_grid_.cell_items(x)) {
    const Tri& T = tris_[t];
    Feature f;
    const V3 p = closest_on_triangle(x, T.a, T.b, T.c, f);
    const Real d2 = (x - p).squaredNorm();
    if (d2 >= best) continue;
    best = d2;
    best_p = p;
    switch (f) {
      case Feature::face:
        best_n = T.face_normal;
        break;
      case Feature::edge_ab:
        best_n = T.edge_normal[0];
        break;
      case Feature::edge_bc:
        best_n = T.edge_normal[1];
        break;
      case Feature::edge_ca:
        best_n = T.edge_normal[2];
        break;
      case Feature::vertex_a:
        best_n = T.vertex_normal[0];
        break;
      case Feature::vertex_b:
        best_n = T.vertex_normal[1];
        break;
      case Feature::vertex_c:
        best_n = T.vertex_normal[2];
        break;
    }
  }
  const Real reach = std::max(range_, threshold_);
  if (!(best <= reach * reach)) return reach;  // nothing near: outside, at least this far
  const V3 d = x - best_p;
  const Real len = std::sqrt(best);
  const bool inside = d.dot(best_n) < 0;
  if (normal) *normal = len > 0 ? V3((inside ? -d : d) / len) : best_n;
  return inside ? -len : len;
}

template <class Real>
void MeshShape<Real>::near_vertices(std::span<const V3> x, Csr& out) const {
  if (!vertex_index_) throw InternalError("near_vertices() is for a points-mode mesh collider");
  // A non-finite point is a blow-up that World's state check reports right after the collision
  // pass (with its frame, body and point); until then it, and this pass, meet no vertex.
  if (!std::all_of(x.begin(), x.end(), [](const V3& p) { return p.allFinite(); })) {
    out.offsets.assign(x.size() + 1, 0);
    out.items.clear();
    return;
  }
  vertex_index_->query_points(x, out);
}

template <class Real>
Real MeshShape<Real>::distance(const V3& x, V3& normal) const {
  if (mode_ == MeshColliderMode::triangles) return signed_to_triangles(x, &normal);
  Csr near;
  near_vertices(std::span<const V3>(&x, 1), near);
  return distance(x, normal, near.row(0));
}

template <class Real>
Real MeshShape<Real>::distance(const V3& x, V3& normal, std::span<const Index> near) const {
  if (mode_ == MeshColliderMode::triangles) return signed_to_triangles(x, &normal);
  Real best = std::numeric_limits<Real>::infinity();
  V3 best_v = V3::Zero();
  for (Index v : near) {  // ascending: the first of equally near vertices wins
    const Real d2 = (x - vertices_[v]).squaredNorm();
    if (d2 < best) best = d2, best_v = vertices_[v];
  }
  if (!(best <= threshold_ * threshold_)) return threshold_;  // no vertex within the threshold
  const V3 d = x - best_v;
  const Real len = std::sqrt(best);
  normal = len > 0 ? V3(d / len) : V3::UnitY();
  return len - threshold_;
}

template <class Real>
Real MeshShape<Real>::surface_distance(const V3& x) const {
  return signed_to_triangles(x, nullptr);
}

template <class Real>
int MeshShape<Real>::crossings_above(const V3& x) const {
  const Real qx = std::floor((x.x() - xz_origin_.x()) / xz_cell_), qz = std::floor((x.z() - xz_origin_.z()) / xz_cell_);
  if (!(qx >= 0 && qx < Real(xz_n_[0]) && qz >= 0 && qz < Real(xz_n_[1]))) return 0;
  const std::size_t cell = std::size_t(qz) * xz_n_[0] + std::size_t(qx);
  int count = 0;
  for (Index k = xz_offsets_[cell]; k < xz_offsets_[cell + 1]; ++k) {
    const Tri& T = tris_[xz_items_[k]];
    // Barycentric coordinates of (x, z) in the triangle's shadow, strict: a ray exactly through
    // an edge or a vertex is missed (a measure-zero case for simulated positions).
    const Real ax = T.a.x() - x.x(), az = T.a.z() - x.z();
    const Real bx = T.b.x() - x.x(), bz = T.b.z() - x.z();
    const Real cx = T.c.x() - x.x(), cz = T.c.z() - x.z();
    const Real wa = bx * cz - bz * cx, wb = cx * az - cz * ax, wc = ax * bz - az * bx;
    if (!((wa > 0 && wb > 0 && wc > 0) || (wa < 0 && wb < 0 && wc < 0))) continue;
    const Real sum = wa + wb + wc;
    const Real y = (wa * T.a.y() + wb * T.b.y() + wc * T.c.y()) / sum;
    if (y > x.y()) ++count;
  }
  return count;
}

template class MeshShape<float>;
template class MeshShape<double>;

}  // namespace softlab::solver
