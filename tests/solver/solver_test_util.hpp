// Small bodies and scenes for the solver tests.
#pragma once

#include "solver/scene/scene.hpp"
#include "solver/soft_body.hpp"

namespace softlab::test {

// A body spec with only the springs on (no SPH, pressure or gravity).
inline BodySpec springs_only(double ks, double kd, double mass) {
  BodySpec b;
  b.name = "test";
  b.mass = mass;
  b.ks = ks;
  b.kd = kd;
  b.weights = {1.0, 0.0, 0.0, 0.0};
  return b;
}

// A scene of one icosphere body, no colliders.
inline Scene icosphere_scene(int subdivisions, double radius, const BodySpec& spec) {
  Scene s;
  s.name = "test";
  s.bodies.push_back(spec);
  s.bodies[0].mesh.generator = "icosphere";
  s.bodies[0].mesh.subdivisions = subdivisions;
  s.bodies[0].mesh.radius = radius;
  return s;
}

}  // namespace softlab::test
