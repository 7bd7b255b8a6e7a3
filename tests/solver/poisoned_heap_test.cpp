// SPDX-License-Identifier: MIT
// Results that do not depend on what the heap held before: in this binary every `new` returns
// memory filled with 0xFF bytes (a NaN in every double), so a value read before it is written
// (an Eigen vector is not zeroed by its default constructor, nor by std::map's operator[])
// poisons the result instead of reading the zeros a fresh page happens to hold.
#include "run/thread_limit.hpp"
#include "solver/collision/mesh_collider.hpp"
#include "solver/mesh/mesh_io.hpp"
#include "solver/world/world.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <map>
#include <new>

// Not inlined: GCC would otherwise see `new T` and the free() inside this delete in one function
// and report a malloc/delete mismatch that is not one (both are this file's own pair).
[[gnu::noinline]] void* operator new(std::size_t n) {
  void* p = std::malloc(n ? n : 1);
  if (!p) throw std::bad_alloc();
  std::memset(p, 0xff, n);
  return p;
}
// The nothrow pair too (std::stable_sort's temporary buffer uses it): a sanitizer's own nothrow
// new would otherwise hand out memory that this file's delete frees with free().
[[gnu::noinline]] void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  void* p = std::malloc(n ? n : 1);
  if (p) std::memset(p, 0xff, n);
  return p;
}
[[gnu::noinline]] void operator delete(void* p) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete(void* p, std::size_t) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }

namespace softlab {
namespace {

TEST(PoisonedHeap, MeshColliderEdgeNormalsStartFromZero) {
  // The wine glass: a closed solid with concave edges, where a point just inside a wall is
  // nearest to an edge and the edge's pseudonormal decides inside or outside.
  Mesh m = read_mesh(mesh_dir() / "goblet.obj");
  remove_unreferenced_points(m);
  const MeshShape<double> shape(m, MeshColliderMode::triangles, 0.01, 0.05);
  std::map<std::pair<Index, Index>, Vec3d> normal_of;
  for (const Triangle& t : m.triangles) {
    const Vec3d n = (m.points[t[1]] - m.points[t[0]]).cross(m.points[t[2]] - m.points[t[0]]).normalized();
    for (int e = 0; e < 3; ++e) {
      const auto key = std::minmax(t[e], t[(e + 1) % 3]);
      normal_of.try_emplace({key.first, key.second}, Vec3d::Zero()).first->second += n;
    }
  }
  int checked = 0;
  for (const auto& [edge, sum] : normal_of) {  // just inside and just outside every edge's middle
    const Vec3d mid = 0.5 * (m.points[edge.first] + m.points[edge.second]);
    const Vec3d n = sum.normalized();
    for (double side : {-1.0, 1.0}) {
      Vec3d push;
      const double d = shape.distance(mid + side * 1e-5 * n, push);
      ASSERT_EQ(d < 0, side < 0) << "edge " << edge.first << "-" << edge.second << ", side " << side;
      ASSERT_TRUE(push.allFinite());
      ++checked;
    }
  }
  EXPECT_GT(checked, 1000);
}

// Every built-in scene: the same bits on a poisoned heap, with one thread and with two.
TEST(PoisonedHeap, EveryBuiltInSceneRunsTheSameOnOneAndTwoThreads) {
  for (const char* name : {"default", "wine_glass", "face", "space_blobs", "lungs", "cloth"}) {
    std::uint64_t hash[2] = {0, 0};
    for (int threads : {1, 2}) {
      const ThreadLimit limit(threads);
      World<double> w(load_scene(name));
      for (int f = 0; f < 60; ++f) w.advance_frame();
      hash[threads - 1] = w.state_hash();
    }
    EXPECT_EQ(hash[0], hash[1]) << name;
  }
}

}  // namespace
}  // namespace softlab
