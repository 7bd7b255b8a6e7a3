// SPDX-License-Identifier: MIT
// Procedural meshes with exact, tested counts.
#pragma once

#include "solver/mesh/mesh.hpp"

#include <filesystem>
#include <span>
#include <string>
#include <string_view>

namespace softlab::inline solver {

// Where a body's mesh comes from: a generator with its parameters, or a file.
struct MeshSource {
  std::string generator;       // a name of generators(); empty for a file
  std::filesystem::path file;  // resolved against the scene file's folder, then the mesh folder
  int segments = 32;
  int rings = 63;
  int subdivisions = 2;
  int side = 1;
  int divisions = 10;
  double radius = 0.5;
  double size = 1.0;
  // Repairs a scene may ask for before the mesh becomes a body (solver/mesh/mesh_report.hpp).
  bool weld = false;         // merge coincident points, so the triangles share their edges
  bool orient = false;       // wind every triangle one way, closed parts outward
  bool close_holes = false;  // an open mesh with gas: cap each boundary loop with a fan
};

// The generators, by name: {name, builder, one-line doc}. Adding one is its function and one
// line of this table (solver/mesh/generators.cpp).
struct GeneratorInfo {
  std::string_view name;
  Mesh (*build)(const MeshSource&);
  std::string_view doc;
  double (*points)(const MeshSource&);  // how many points build() makes, before it allocates
};
[[nodiscard]] std::span<const GeneratorInfo> generators();
// The generator called `name`; throws InputError naming the known ones otherwise.
[[nodiscard]] const GeneratorInfo& find_generator(std::string_view name);

// UV sphere of `segments` meridians and `rings` latitude bands, y up, outward winding:
// 2 + segments·(rings − 1) points, 2·segments·(rings − 1) triangles. The seed's soft body is
// uv_sphere(32, 63): 1,986 points, 3,968 triangles, 5,952 edges.
[[nodiscard]] Mesh uv_sphere(int segments, int rings, double radius);

// Icosahedron subdivided `subdivisions` times and projected onto the sphere:
// 10·4^s + 2 points (162 for s = 2, the seed's "space blob").
[[nodiscard]] Mesh icosphere(int subdivisions, double radius);

// A closed lung-like lobe: a UV sphere reshaped into a tall body with a flattened medial face
// (−x for a right lobe) and a wider base, height ≈ 2·radius. Star-shaped, so it stays closed,
// consistently wound and outward. `side` = +1 for a right lobe, −1 for a mirrored left one.
[[nodiscard]] Mesh lung_lobe(int segments, int rings, double radius, int side = 1);

// A square floor in the y = 0 plane, centred on the origin, divisions × divisions quads split
// into triangles facing +y. Open.
[[nodiscard]] Mesh floor_grid(int divisions, double size);

}  // namespace softlab::solver
