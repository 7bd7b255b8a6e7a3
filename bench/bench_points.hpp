// SPDX-License-Identifier: MIT
// Point sets for the benchmarks: uniform random points in a cube sized for a target number of
// neighbours, jittered into several frames so that every timed iteration sees moved points
// (identical input would flatter branchy code).
#pragma once

#include "core/types.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <vector>

namespace softlab::bench {

struct MovingPoints {
  std::vector<std::vector<Vec3d>> frames;
  double radius = 1.0;
  double side = 1.0;
};

// n points in a cube with `neighbours` expected neighbours within radius 1, `frame_count`
// frames each moved by up to 0.1 radius per axis from the last (reflected at the walls).
inline MovingPoints moving_points(std::size_t n, double neighbours, int frame_count, unsigned seed = 1) {
  MovingPoints m;
  const double density = neighbours / (4.0 / 3.0 * std::numbers::pi);
  m.side = std::cbrt(static_cast<double>(n) / density);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, m.side), jitter(-0.1, 0.1);
  std::vector<Vec3d> p(n);
  for (auto& x : p) x = {u(rng), u(rng), u(rng)};
  for (int f = 0; f < frame_count; ++f) {
    m.frames.push_back(p);
    for (auto& x : p)
      for (int a = 0; a < 3; ++a) {
        double v = x[a] + jitter(rng);
        if (v < 0) v = -v;
        if (v > m.side) v = 2 * m.side - v;
        x[a] = v;
      }
  }
  return m;
}

// Points in a cube of edge `side`, moving like moving_points (the collision-grid series).
inline std::vector<std::vector<Vec3d>> moving_box_points(std::size_t n, double side, double step, int frame_count,
                                                         unsigned seed = 1) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, side), jitter(-step, step);
  std::vector<Vec3d> p(n);
  for (auto& x : p) x = {u(rng), u(rng), u(rng)};
  std::vector<std::vector<Vec3d>> frames;
  const double top = std::nextafter(side, 0.0);  // stay inside [0, side): the seed's (200/C)³ cells
  for (int f = 0; f < frame_count; ++f) {
    frames.push_back(p);
    for (auto& x : p)
      for (int a = 0; a < 3; ++a) {
        double v = x[a] + jitter(rng);
        if (v < 0) v = -v;
        if (v > top) v = 2 * top - v;
        x[a] = v;
      }
  }
  return frames;
}

// A permutation listing the points in Morton (Z-curve) order of their cells of edge `cell`.
inline std::vector<Index> morton_order(const std::vector<Vec3d>& pts, double cell) {
  const auto spread = [](std::uint64_t v) {  // 21 bits → every third bit
    v &= 0x1fffff;
    v = (v | v << 32) & 0x1f00000000ffffULL;
    v = (v | v << 16) & 0x1f0000ff0000ffULL;
    v = (v | v << 8) & 0x100f00f00f00f00fULL;
    v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
    v = (v | v << 2) & 0x1249249249249249ULL;
    return v;
  };
  std::vector<std::pair<std::uint64_t, Index>> keys(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const auto c = [&](int a) { return static_cast<std::uint64_t>(std::max(0.0, pts[i][a] / cell)); };
    keys[i] = {spread(c(0)) | spread(c(1)) << 1 | spread(c(2)) << 2, static_cast<Index>(i)};
  }
  std::sort(keys.begin(), keys.end());
  std::vector<Index> order(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) order[i] = keys[i].second;
  return order;
}

}  // namespace softlab::bench
