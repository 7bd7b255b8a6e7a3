// SPDX-License-Identifier: MIT
// Scenes built in code, shared by the tests, the accuracy lab and the benchmarks, so that what
// is benchmarked is what is verified (as Box2D's shared/benchmarks.h serves its tests and apps).
#pragma once

#include "solver/scene/scene.hpp"

namespace softlab::inline solver {

// A body spec with only the springs on (no SPH, pressure or gravity).
[[nodiscard]] BodySpec springs_only(double ks, double kd, double mass);

// A scene of one icosphere body, no colliders (gravity as Scene's default).
[[nodiscard]] Scene icosphere_scene(int subdivisions, double radius, const BodySpec& spec);

// The lab's test body: an icosphere of one material (no SPH unless weights say so).
struct Blob {
  const char* name = "blob";
  int subdivisions = 2;  // 162 points
  double radius = 0.5;
  double mass = 1.0;
  double ks = 50, kd = 0;
  double pressure_n = 0;
  Weights weights{1.0, 0.0, 0.0, 0.0};
};
[[nodiscard]] BodySpec blob_body(const Blob& b);

// A scene named `name` holding one body, without gravity or colliders.
[[nodiscard]] Scene one_body_scene(const char* name, const BodySpec& body);

// The default scene's body as an icosphere of 10·4^s + 2 points (uniform valence, so one time
// step suits every size; a UV sphere's pole has one spring per segment and gets stiffer as it
// grows), with the same mass per point and h scaled with the point spacing so every size has
// about the same number of SPH neighbours; the grid backend.
[[nodiscard]] Scene default_scene_as_icosphere(int subdivisions);

// The space-blobs scene with n blobs on a cubic lattice (0.3 m apart, the scene file's
// `copies` lattice cut at n) in a box that fits them.
[[nodiscard]] Scene space_blobs_scene(int n);

}  // namespace softlab::solver
