// SPDX-License-Identifier: MIT
// Contacts between bodies: the broad phase (only points inside another body's grown box are
// searched) against an all-pairs reference written out here, bit for bit, with every backend.
#include "solver/collision/body_collision.hpp"
#include "run/thread_limit.hpp"
#include "solver/scene/library.hpp"
#include "solver/world/world.hpp"
#include "test_util.hpp"

#include <gtest/gtest.h>

#include <random>

namespace softlab {
namespace {

// Every point of every body against every point of every other body, partners in global order
// (bodies in order, then points): the response of solver/collision/body_collision.hpp.
std::size_t all_pairs(std::vector<SoftBody<double>>& bodies, double d, double e) {
  struct P {
    Vec3d x, v;
    double m;
    std::size_t body, point;
  };
  std::vector<P> all;
  for (std::size_t b = 0; b < bodies.size(); ++b)
    for (std::size_t i = 0; i < bodies[b].size(); ++i)
      all.push_back({bodies[b].x[i], bodies[b].v[i], bodies[b].point_mass(), b, i});
  std::size_t touching = 0;
  std::vector<Vec3d> dx(all.size(), Vec3d::Zero()), dv(all.size(), Vec3d::Zero());
  for (std::size_t i = 0; i < all.size(); ++i) {
    bool contact = false;
    for (std::size_t j = 0; j < all.size(); ++j) {
      if (all[j].body == all[i].body) continue;
      const Vec3d diff = all[i].x - all[j].x;
      const double len = diff.norm();
      if (!(len < d)) continue;
      contact = true;
      const Vec3d n = len > 0 ? Vec3d(diff / len) : Vec3d::UnitY();
      const double w = all[j].m / (all[i].m + all[j].m);
      dx[i] += w * (d - len) * n;
      const double vn = (all[i].v - all[j].v).dot(n);
      if (vn < 0) dv[i] -= w * (1 + e) * vn * n;
    }
    touching += contact;
  }
  for (std::size_t i = 0; i < all.size(); ++i) {
    bodies[all[i].body].x[all[i].point] += dx[i];
    bodies[all[i].body].v[all[i].point] += dv[i];
  }
  return touching;
}

// `count` clouds of `points` points, each in a cube of side `size` around a random centre in a
// box of side `spread` (small spread: overlapping clusters; large: mostly apart), shifted by
// `offset`; with `shared`, each body's second point in the place of the last body's first
// (zero-length pairs).
std::vector<SoftBody<double>> clouds(int count, int points, double size, double spread, double offset, unsigned seed,
                                     bool shared = false) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<SoftBody<double>> bodies;
  for (int b = 0; b < count; ++b) {
    const Vec3d c = Vec3d(u(rng), u(rng), u(rng)) * spread + Vec3d::Constant(offset);
    std::vector<Vec3d> x;
    for (int i = 0; i < points; ++i) x.push_back(c + size * Vec3d(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5));
    if (shared && b > 0 && points > 2) x[1] = bodies.back().x[0];  // the same place as a point of the last body
    BodySpec spec = springs_only(0, 0, 0.5 + b);
    spec.name = "cloud" + std::to_string(b);
    bodies.push_back(make_spring_body<double>(spec, x, {}, "brute"));
    for (auto& v : bodies.back().v) v = Vec3d(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5);
  }
  return bodies;
}

TEST(BodyCollision, BroadPhaseGivesTheAllPairsAnswerBitForBit) {
  struct Case {
    const char* what;
    int count, points;
    double size, spread, offset;
    bool shared;
  };
  const Case cases[] = {
      {"overlapping clusters", 12, 60, 0.2, 0.3, 0.0, true},
      {"mostly apart", 40, 80, 0.1, 0.8, 0.0, false},
      {"negative coordinates", 20, 40, 0.15, 0.5, -3.7, true},
      {"all in one place", 6, 50, 1e-3, 1e-3, 0.0, true},
  };
  const double d = 0.03, e = 0.3;
  for (const Case& c : cases)
    for (const char* backend : {"dynamic_grid", "grid", "brute", "kdtree"}) {
      SCOPED_TRACE(std::string(c.what) + ", " + backend);
      std::vector<SoftBody<double>> mine = clouds(c.count, c.points, c.size, c.spread, c.offset, 7, c.shared);
      std::vector<SoftBody<double>> ref = clouds(c.count, c.points, c.size, c.spread, c.offset, 7, c.shared);
      BodyCollision<double> contact(d, e, backend);
      const std::size_t touching = contact.resolve(mine);
      EXPECT_EQ(touching, all_pairs(ref, d, e));
      for (std::size_t b = 0; b < mine.size(); ++b)
        for (std::size_t i = 0; i < mine[b].size(); ++i) {
          ASSERT_EQ(mine[b].x[i], ref[b].x[i]) << "body " << b << " point " << i;
          ASSERT_EQ(mine[b].v[i], ref[b].v[i]) << "body " << b << " point " << i;
        }
      if (std::string(c.what) == "mostly apart") {  // the broad phase searched only some points
        EXPECT_GT(touching, 0u);
        EXPECT_LT(contact.last_candidates(), std::size_t(c.count * c.points) / 2);
      }
    }
}

TEST(BodyCollision, BodiesWhoseBoxesDoNotMeetAreNotSearched) {
  std::vector<SoftBody<double>> bodies = clouds(2, 20, 0.1, 0.0, 0.0, 3);
  bodies[1].x = bodies[0].x;
  double lo = bodies[0].x[0].x(), hi = lo;
  for (const auto& p : bodies[0].x) lo = std::min(lo, p.x()), hi = std::max(hi, p.x());
  for (auto& p : bodies[1].x) p.x() += hi - lo + 0.031;  // boxes 0.031 apart, contact distance 0.03
  BodyCollision<double> contact(0.03, 0.3, "dynamic_grid");
  EXPECT_EQ(contact.resolve(bodies), 0u);
  EXPECT_EQ(contact.last_candidates(), 0u);
  for (auto& p : bodies[1].x) p.x() -= 0.002;  // now 0.029 apart: the facing sides are searched
  contact.resolve(bodies);
  EXPECT_GT(contact.last_candidates(), 0u);
  EXPECT_LT(contact.last_candidates(), 40u);
}

// Bodies made at one place with contacts on once rose by d/2 a step forever; they are refused at
// the start, naming both bodies and the nearest pair's points. Apart, they are accepted.
TEST(BodyCollision, BodiesThatStartInContactAreRefused) {
  BodySpec a = springs_only(100, 0.1, 1.0), b = a;
  a.name = "a";
  b.name = "b";
  Scene scene = icosphere_scene(1, 0.2, a);
  scene.contact_distance = 0.01;
  b.mesh = scene.bodies[0].mesh;
  scene.bodies.push_back(b);
  test::expect_input_error([&] { World<double> w(scene); },
                           {"bodies 'a' and 'b' start in contact", "contact_distance 0.01"});
  scene.bodies[1].translate = Vec3d(0.405, 0, 0);  // 0.005 apart: still closer than 0.01
  test::expect_input_error([&] { World<double> w(scene); }, {"start in contact"});
  scene.bodies[1].translate = Vec3d(0.42, 0, 0);
  EXPECT_NO_THROW(World<double> w(scene));
  scene.contact_distance = 0;  // no contacts: bodies may overlap as before
  scene.bodies[1].translate = Vec3d::Zero();
  EXPECT_NO_THROW(World<double> w(scene));
}

// 16 space blobs piled up (contacts from about step 280): the broad phase's parallel passes
// give the same bits on one thread and on two.
TEST(BodyCollision, PiledBlobsGiveTheSameBitsOnOneAndTwoThreads) {
  const auto run = [](int threads, double contact_distance) {
    const ThreadLimit limit(threads);
    Scene scene = space_blobs_scene(16);
    scene.contact_distance = contact_distance;
    World<double> w(scene);
    for (int k = 0; k < 340; ++k) w.step();
    return w.state_hash();
  };
  const Scene scene = space_blobs_scene(16);
  const std::uint64_t one = run(1, scene.contact_distance);
  EXPECT_EQ(one, run(2, scene.contact_distance));
  EXPECT_NE(one, run(1, 0.0));  // the blobs did touch: without contacts the state differs
}

}  // namespace
}  // namespace softlab
