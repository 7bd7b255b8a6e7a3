// SPDX-License-Identifier: MIT
#include "solver/scene/library.hpp"

#include <cmath>

namespace softlab::inline solver {

BodySpec springs_only(double ks, double kd, double mass) {
  BodySpec b;
  b.name = "test";
  b.mass = mass;
  b.ks = ks;
  b.kd = kd;
  b.weights = {1.0, 0.0, 0.0, 0.0};
  return b;
}

Scene icosphere_scene(int subdivisions, double radius, const BodySpec& spec) {
  Scene s;
  s.name = "test";
  s.bodies.push_back(spec);
  s.bodies[0].mesh.generator = "icosphere";
  s.bodies[0].mesh.subdivisions = subdivisions;
  s.bodies[0].mesh.radius = radius;
  return s;
}

BodySpec blob_body(const Blob& blob) {
  BodySpec b;
  b.name = blob.name;
  b.mesh.generator = "icosphere";
  b.mesh.subdivisions = blob.subdivisions;
  b.mesh.radius = blob.radius;
  b.mass = blob.mass;
  b.ks = blob.ks;
  b.kd = blob.kd;
  b.pressure_n = blob.pressure_n;
  b.weights = blob.weights;
  return b;
}

Scene one_body_scene(const char* name, const BodySpec& body) {
  Scene s;
  s.name = name;
  s.bodies.push_back(body);
  s.gravity = Vec3d::Zero();
  return s;
}

Scene default_scene_as_icosphere(int subdivisions) {
  Scene s = load_scene("default");
  s.backend = "grid";
  BodySpec& b = s.bodies[0];
  b.mesh.generator = "icosphere";
  b.mesh.subdivisions = subdivisions;
  const double n = 10.0 * std::pow(4.0, subdivisions) + 2;
  b.sph_h *= std::sqrt(1986.0 / n);
  b.mass *= n / 1986.0;
  return s;
}

Scene space_blobs_scene(int n) {
  Scene s = load_scene("space_blobs");
  BodySpec blob = s.bodies.front();
  const int side = static_cast<int>(std::ceil(std::cbrt(static_cast<double>(n))));
  const double half = 0.15 * side + 0.1;
  blob.name = "blob";
  blob.copies = {side, side, side};
  blob.spacing = Vec3d::Constant(0.3);
  blob.translate = Vec3d(-0.15 * (side - 1), 0.15, -0.15 * (side - 1));
  s.bodies = lattice_copies(blob, static_cast<std::size_t>(n));
  for (ColliderSpec& c : s.colliders)  // the walls move out to the lattice
    if (c.kind == ColliderSpec::Kind::plane && c.normal.y() == 0) c.point = -half * c.normal;
  return s;
}

}  // namespace softlab::solver
