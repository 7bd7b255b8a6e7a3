// SPDX-License-Identifier: MIT
#include "solver/mesh/generators.hpp"

#include <array>

#include <cmath>
#include <map>
#include <numbers>
#include <string>

namespace softlab::inline solver {

namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw InputError(what);
}

// Generators build their faces in one consistent order; this makes that order outward.
void orient_outward(Mesh& mesh) {
  if (signed_volume(mesh) < 0)
    for (Triangle& t : mesh.triangles) std::swap(t[1], t[2]);
}

}  // namespace

Mesh uv_sphere(int segments, int rings, double radius) {
  require(segments >= 3, "uv_sphere: segments must be at least 3 (got " + std::to_string(segments) + ")");
  require(rings >= 2, "uv_sphere: rings must be at least 2 (got " + std::to_string(rings) + ")");
  require(radius > 0 && std::isfinite(radius), "uv_sphere: radius must be positive and finite");
  const double pi = std::numbers::pi;
  Mesh m;
  m.points.push_back({0, radius, 0});
  for (int k = 1; k < rings; ++k) {
    const double theta = pi * k / rings;
    for (int s = 0; s < segments; ++s) {
      const double phi = 2 * pi * s / segments;
      m.points.push_back({radius * std::sin(theta) * std::cos(phi), radius * std::cos(theta),
                          radius * std::sin(theta) * std::sin(phi)});
    }
  }
  m.points.push_back({0, -radius, 0});
  const auto ring = [&](int k, int s) -> Index { return static_cast<Index>(1 + (k - 1) * segments + (s % segments)); };
  const Index bottom = static_cast<Index>(m.points.size() - 1);
  for (int s = 0; s < segments; ++s) m.triangles.push_back({0, ring(1, s + 1), ring(1, s)});
  for (int k = 1; k + 1 < rings; ++k)
    for (int s = 0; s < segments; ++s) {
      m.triangles.push_back({ring(k, s), ring(k, s + 1), ring(k + 1, s + 1)});
      m.triangles.push_back({ring(k, s), ring(k + 1, s + 1), ring(k + 1, s)});
    }
  for (int s = 0; s < segments; ++s) m.triangles.push_back({bottom, ring(rings - 1, s), ring(rings - 1, s + 1)});
  orient_outward(m);
  return m;
}

Mesh icosphere(int subdivisions, double radius) {
  require(subdivisions >= 0 && subdivisions <= 10,
          "icosphere: subdivisions must be in 0..10 (got " + std::to_string(subdivisions) + ")");
  require(radius > 0 && std::isfinite(radius), "icosphere: radius must be positive and finite");
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  Mesh m;
  m.points = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
              {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  m.triangles = {{0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                 {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                 {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (Vec3d& p : m.points) p.normalize();
  for (int level = 0; level < subdivisions; ++level) {
    std::map<std::pair<Index, Index>, Index> midpoint;
    const auto mid = [&](Index a, Index b) {
      const auto key = std::minmax(a, b);
      auto [it, inserted] = midpoint.try_emplace({key.first, key.second}, 0);
      if (inserted) {
        it->second = static_cast<Index>(m.points.size());
        m.points.push_back((m.points[a] + m.points[b]).normalized());
      }
      return it->second;
    };
    std::vector<Triangle> next;
    next.reserve(m.triangles.size() * 4);
    for (const Triangle& tri : m.triangles) {
      const Index ab = mid(tri[0], tri[1]), bc = mid(tri[1], tri[2]), ca = mid(tri[2], tri[0]);
      next.push_back({tri[0], ab, ca});
      next.push_back({tri[1], bc, ab});
      next.push_back({tri[2], ca, bc});
      next.push_back({ab, bc, ca});
    }
    m.triangles = std::move(next);
  }
  for (Vec3d& p : m.points) p *= radius;
  orient_outward(m);
  return m;
}

Mesh lung_lobe(int segments, int rings, double radius, int side) {
  Mesh m = uv_sphere(segments, rings, 1.0);
  require(side == 1 || side == -1, "lung_lobe: side must be +1 or -1");
  for (Vec3d& p : m.points) {
    const Vec3d d = p;                // unit direction
    double r = 1.0 + 0.2 * (-d.y());  // wider towards the base
    Vec3d q = r * d;
    q.x() *= 0.6;
    q.z() *= 0.45;
    // The medial face (towards the heart, −x for a right lobe) is flattened, most at mid-height.
    if (q.x() < 0) q.x() *= 0.55 - 0.15 * (1.0 - d.y() * d.y());
    q.x() *= side;  // a left lobe is the mirror image; orient_outward restores the winding
    p = radius * q;
  }
  orient_outward(m);
  return m;
}

Mesh floor_grid(int divisions, double size) {
  require(divisions >= 1, "floor: divisions must be at least 1");
  require(size > 0 && std::isfinite(size), "floor: size must be positive and finite");
  Mesh m;
  const int n = divisions + 1;
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < n; ++k)
      m.points.push_back({size * (double(i) / divisions - 0.5), 0.0, size * (double(k) / divisions - 0.5)});
  const auto at = [n](int i, int k) { return static_cast<Index>(i * n + k); };
  for (int i = 0; i < divisions; ++i)
    for (int k = 0; k < divisions; ++k) {
      // Counter-clockwise seen from +y: (x, z) → (x, z + 1) → (x + 1, z + 1) has normal +y.
      m.triangles.push_back({at(i, k), at(i, k + 1), at(i + 1, k + 1)});
      m.triangles.push_back({at(i, k), at(i + 1, k + 1), at(i + 1, k)});
    }
  return m;
}

namespace {
// Point counts in double, so that no parameter overflows them (the counts of the comments above).
double sphere_points(const MeshSource& s) { return 2.0 + double(s.segments) * (double(s.rings) - 1.0); }

constexpr std::array<GeneratorInfo, 4> kGenerators{{
    {"uv_sphere", [](const MeshSource& s) { return uv_sphere(s.segments, s.rings, s.radius); },
     "UV sphere: segments, rings, radius (the seed's body: 32, 63)", sphere_points},
    {"icosphere", [](const MeshSource& s) { return icosphere(s.subdivisions, s.radius); },
     "subdivided icosahedron: subdivisions, radius (2: the 162-point space blob)",
     [](const MeshSource& s) { return 10.0 * std::pow(4.0, s.subdivisions) + 2.0; }},
    {"lung", [](const MeshSource& s) { return lung_lobe(s.segments, s.rings, s.radius, s.side); },
     "a lung-like lobe: segments, rings, radius, side (+1 right, -1 left)", sphere_points},
    {"floor", [](const MeshSource& s) { return floor_grid(s.divisions, s.size); },
     "a square open floor in y = 0: divisions, size",
     [](const MeshSource& s) { return (double(s.divisions) + 1.0) * (double(s.divisions) + 1.0); }},
}};
}  // namespace

std::span<const GeneratorInfo> generators() { return kGenerators; }

const GeneratorInfo& find_generator(std::string_view name) { return named_entry(kGenerators, name, "generator"); }

}  // namespace softlab::solver
