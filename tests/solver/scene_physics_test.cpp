// SPDX-License-Identifier: MIT
// The pieces the seed's experiments add to the solver: mesh colliders, the caps of open
// meshes, contacts between bodies, breathing and the lung constraint.
#include "solver/collision/mesh_collider.hpp"
#include "solver/forces/pressure_force.hpp"
#include "solver/measures/measures.hpp"
#include "solver/mesh/generators.hpp"
#include "solver/scene/library.hpp"
#include "solver/world/gas_control.hpp"
#include "solver/world/world.hpp"
#include "test_util.hpp"

#include <cmath>
#include <random>

namespace softlab {
namespace {

// Distance from x to triangle abc by brute force over a fine barycentric grid refined by
// projection: the exact closest point is the minimum of the face projection (if inside) and
// the three edge segments.
double brute_distance(const Vec3d& x, const Mesh& m) {
  double best = std::numeric_limits<double>::infinity();
  const auto seg = [&](const Vec3d& a, const Vec3d& b) {
    const Vec3d ab = b - a;
    const double t = std::clamp((x - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    return (x - (a + t * ab)).norm();
  };
  for (const Triangle& t : m.triangles) {
    const Vec3d &a = m.points[t[0]], &b = m.points[t[1]], &c = m.points[t[2]];
    const Vec3d n = (b - a).cross(c - a).normalized();
    const Vec3d p = x - n.dot(x - a) * n;
    const bool in =
        n.dot((b - a).cross(p - a)) >= 0 && n.dot((c - b).cross(p - b)) >= 0 && n.dot((a - c).cross(p - c)) >= 0;
    best = std::min({best, in ? (x - p).norm() : best, seg(a, b), seg(b, c), seg(c, a)});
  }
  return best;
}

TEST(MeshCollider, ExactSignedDistanceMatchesBruteForceAndTheRayParity) {
  const Mesh m = icosphere(2, 1.0);
  const double range = 0.3;
  const MeshShape<double> shape(m, MeshColliderMode::triangles, 0.01, range);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.4, 1.4);
  int near = 0;
  for (int k = 0; k < 3000; ++k) {
    const Vec3d x(u(rng), u(rng), u(rng));
    Vec3d n;
    const double d = shape.distance(x, n);
    const double ref = brute_distance(x, m);
    if (ref >= range) {
      EXPECT_GE(d, 0.0);  // beyond the range only a positive bound is promised
      continue;
    }
    ++near;
    ASSERT_NEAR(std::abs(d), ref, 1e-12) << x.transpose();
    const bool inside = shape.crossings_above(x) % 2 == 1;  // a ray leaves a closed solid once
    EXPECT_EQ(d < 0, inside) << x.transpose() << " d " << d;
    // Pushing along the normal by −d lands on the surface.
    EXPECT_NEAR(brute_distance(x - d * n, m), 0.0, 1e-9);
  }
  EXPECT_GT(near, 500);
}

TEST(MeshCollider, PointModeSeesOnlyTheVertices) {
  const Mesh m = icosphere(0, 1.0);  // 12 vertices, far apart
  const MeshShape<double> points(m, MeshColliderMode::points, 0.05, 0.05);
  const MeshShape<double> exact(m, MeshColliderMode::triangles, 0.05, 0.05);
  const Triangle& t = m.triangles[0];
  const Vec3d centre = (m.points[t[0]] + m.points[t[1]] + m.points[t[2]]) / 3.0;
  const Vec3d just_inside = centre * 0.99;
  Vec3d n;
  EXPECT_GT(points.distance(just_inside, n), 0.0);  // between vertices: nothing to hit
  EXPECT_LT(exact.distance(just_inside, n), 0.0);   // inside the solid
  const Vec3d near_vertex = m.points[t[0]] * 1.02;
  EXPECT_LT(points.distance(near_vertex, n), 0.0);
  EXPECT_NEAR(n.dot(m.points[t[0]].normalized()), 1.0, 1e-9);
}

TEST(MeshCollider, OpenMeshesAreRefusedInExactMode) {
  test::expect_input_error([] { MeshShape<double> s(floor_grid(4, 1.0), MeshColliderMode::triangles, 0.01, 0.01); },
                           {"closed", "boundary edges"});
}

// An icosphere with the triangles around its top vertex removed: an open body with one
// boundary loop, the face's situation in miniature.
Mesh open_sphere() {
  Mesh m = icosphere(2, 0.5);
  std::vector<Triangle> kept;
  for (const Triangle& t : m.triangles)
    if (t[0] != 0 && t[1] != 0 && t[2] != 0) kept.push_back(t);
  m.triangles = kept;
  remove_unreferenced_points(m);
  return m;
}

TEST(OpenMeshCaps, CloseTheVolumeAndKeepForcesBalancedAndConservative) {
  BodySpec spec = springs_only(10, 0, 1);
  spec.weights.gamma = 1;
  spec.pressure_n = 2;
  spec.mesh.close_holes = true;
  const Mesh m = open_sphere();
  SoftBody<double> b = make_soft_body<double>(spec, m, "brute");
  ASSERT_EQ(b.caps().size(), 1u);
  const SoftBody<double> closed = make_soft_body<double>(spec, icosphere(2, 0.5), "brute");
  const double full = enclosed_volume<double>(closed.x, closed.triangles());
  const double capped = body_volume<double>(b, b.x);
  EXPECT_GT(capped, 0.97 * full);  // the cap replaces a small spherical cap by a flat fan
  EXPECT_LT(capped, full);
  std::vector<Vec3d> f(b.size(), Vec3d::Zero());
  accumulate_pressure_forces<double>(b, b.x, 1.0, f);
  Vec3d sum = Vec3d::Zero();
  double scale = 0;
  for (const auto& fi : f) sum += fi, scale += fi.norm();
  EXPECT_LT(sum.norm(), 1e-12 * scale);  // no net force: the open body does not drift
  // The force is −∂(−N ln V)/∂x = N ∇V / V: check two coordinates by central differences.
  for (std::size_t i : {std::size_t(0), std::size_t(b.caps()[0][0])}) {
    for (int c = 0; c < 3; ++c) {
      std::vector<Vec3d> xp = b.x, xm = b.x;
      const double h = 1e-6;
      xp[i][c] += h;
      xm[i][c] -= h;
      const double grad = (std::log(body_volume<double>(b, xp)) - std::log(body_volume<double>(b, xm))) / (2 * h);
      EXPECT_NEAR(f[i][c], spec.pressure_n * grad, 1e-6 * std::abs(spec.pressure_n * grad) + 1e-9) << i << " " << c;
    }
  }
}

TEST(BodyContacts, ConserveMomentumAndKeepBodiesApart) {
  BodySpec a = springs_only(200, 0.1, 1);
  a.weights = {1.0, 0.0, 0.0, 0.0};
  a.mesh.generator = "icosphere";
  a.mesh.subdivisions = 2;
  a.mesh.radius = 0.1;
  a.translate = {-0.15, 0, 0};
  a.velocity = {1, 0, 0};
  BodySpec b = a;
  b.translate = {0.15, 0, 0};
  b.velocity = {-1, 0, 0};
  b.mass = 3;
  Scene s;
  s.bodies = {a, b};
  s.gravity = Vec3d::Zero();
  s.dt = 2.5e-4;
  s.contact_distance = 0.01;
  World<double> w(s);
  const auto momentum = [&] {
    Vec3d p = Vec3d::Zero();
    for (const auto& body : w.bodies())
      for (const auto& v : body.v) p += body.point_mass() * v;
    return p;
  };
  const Vec3d p0 = momentum();
  std::size_t touched = 0;
  for (int n = 0; n < 1600; ++n) {
    w.step();
    touched = std::max(touched, static_cast<std::size_t>(w.stats()[Measure::contacts]));
  }
  EXPECT_GT(touched, 0u);
  EXPECT_LT((momentum() - p0).norm(), 1e-10);
  // They bounced: the light body now moves left.
  Vec3d va = Vec3d::Zero();
  for (const auto& v : w.bodies()[0].v) va += v;
  EXPECT_LT(va.x(), 0.0);
  // And never passed through each other.
  double gap = std::numeric_limits<double>::infinity();
  for (const auto& p : w.bodies()[0].x)
    for (const auto& q : w.bodies()[1].x) gap = std::min(gap, (p - q).norm());
  EXPECT_GT(gap, 0.0);
  EXPECT_LT(w.bodies()[0].x[0].x(), w.bodies()[1].x[0].x());
}

TEST(Breathing, RedrawsWithinTheRangeEveryPeriodReproducibly) {
  BodySpec::Breathing br{0.5, 1.0, 3.0, 42};
  std::vector<double> draws;
  for (int k = 0; k < 200; ++k) {
    const double n = breathing_gas(br, 0, 0.5 * k + 0.1, -1);
    EXPECT_GE(n, 1.0);
    EXPECT_LT(n, 3.0);
    EXPECT_EQ(n, breathing_gas(br, 0, 0.5 * k + 0.4, -1));  // constant within a period
    draws.push_back(n);
  }
  double mean = 0;
  for (double d : draws) mean += d / double(draws.size());
  EXPECT_NEAR(mean, 2.0, 0.15);                                             // uniform on [1, 3]
  EXPECT_NE(breathing_gas(br, 0, 0.1, -1), breathing_gas(br, 1, 0.1, -1));  // bodies differ
  EXPECT_EQ(breathing_gas({0, 1, 3, 42}, 0, 0.1, 7.0), 7.0);                // off
}

TEST(LungConstraint, FollowsTheSigmoidPressureVolumeCurve) {
  BodySpec spec = springs_only(50, 0.05, 1);
  spec.weights.gamma = 1;
  spec.lung.on = true;
  spec.lung.frames_per_phase = 10;
  SoftBody<double> body = make_soft_body<double>(spec, icosphere(2, 0.1), "brute");
  LungState s;
  const auto curve = [&](double p, double c) {
    return spec.lung.a + spec.lung.b / (1 + std::exp(-(p - c) / spec.lung.d));
  };
  for (long long f = 1; f <= 40; ++f) {
    advance_lung(body, s, f, static_cast<double>(body.rest_volume()) * 1.0);
    const bool inhaling = ((f - 1) / 10) % 2 == 0;
    EXPECT_EQ(s.inhaling, inhaling) << f;
    const double p = inhaling ? 4.0 * double((f - 1) % 10 + 1) : 40.0 - 4.0 * double((f - 1) % 10 + 1);
    EXPECT_NEAR(s.pressure, p, 1e-12) << f;
    EXPECT_NEAR(s.target, curve(p, inhaling ? 20.0 : 10.0), 1e-12) << f;
    EXPECT_GE(body.gas_n, 0.0);
  }
}

}  // namespace
}  // namespace softlab
