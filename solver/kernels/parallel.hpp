// SPDX-License-Identifier: MIT
// The parallel patterns the solver uses. All give results that do not depend on the number of
// threads: per-point and per-body loops write only to their own point or body (gather, never
// scatter), and sums are reduced over a fixed split of the range.
#pragma once

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>
#include <tbb/partitioner.h>

#include <algorithm>
#include <cstddef>
#include <vector>

namespace softlab::inline solver {

// About 4 blocks per worker for the body sizes we run (1,986 points: 4 blocks of 512).
inline constexpr std::size_t kPointGrain = 512;

// The fixed split of the reproducible sums below: halves until a part has at most this many
// items. All three use it, so pinned_block_sum keeps deterministic_block_sum's bits.
inline constexpr std::size_t kSumGrain = 1024;

// body(begin, end) over consecutive blocks of [0, n). The static partitioner gives each thread
// the same share of the range in every pass, so the points a thread wrote in one pass (forces)
// are in its own cache for the next (integration) instead of in the other core's.
template <class Block>
void parallel_for_blocks(std::size_t n, Block&& block) {
  if (n <= kPointGrain) {  // one block: no task to spawn
    if (n > 0) block(std::size_t{0}, n);
    return;
  }
  tbb::parallel_for(
      tbb::blocked_range<std::size_t>(0, n, kPointGrain),
      [&](const tbb::blocked_range<std::size_t>& r) { block(r.begin(), r.end()); }, tbb::static_partitioner());
}

// Points per chunk of a pass that does several things to each point (for_chunks): 2,048 points'
// positions, velocities and forces (144 KB in double) stay in the core's L2 cache between them.
// The pressure gather, the update and the colliders in one pass ran 0-7 % faster at 163,842
// points than in passes of their own with this chunk, and 5-9 % slower with chunks of 512.
inline constexpr std::size_t kPassChunk = 2048;

// fn(begin, end) over [begin, end) in consecutive chunks of at most kPassChunk points: a pass
// that does two things to each point does both to one chunk while it is in the core's cache.
template <class Fn>
void for_chunks(std::size_t begin, std::size_t end, Fn&& fn) {
  for (std::size_t c = begin; c < end; c += kPassChunk) fn(c, std::min(end, c + kPassChunk));
}

template <class Body>
void parallel_for_points(std::size_t n, Body&& body) {
  parallel_for_blocks(n, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i != end; ++i) body(i);
  });
}

// fn(b) for each of n bodies, side by side, 16 to a task: most multi-body scenes hold many
// small bodies (2,048 space blobs of 162 points), each one block for the per-point loops.
template <class Fn>
void parallel_for_bodies(std::size_t n, Fn&& fn) {
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 16), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t b = r.begin(); b != r.end(); ++b) fn(b);
  });
}

// Σ term(i) over [0, n), bitwise reproducible for any thread count
// (tbb::parallel_deterministic_reduce splits the range the same way every time).
template <class T, class Term>
T deterministic_sum(std::size_t n, T zero, Term&& term) {
  return tbb::parallel_deterministic_reduce(
      tbb::blocked_range<std::size_t>(0, n, kSumGrain), zero,
      [&](const tbb::blocked_range<std::size_t>& r, T acc) {
        for (std::size_t i = r.begin(); i != r.end(); ++i) acc += term(i);
        return acc;
      },
      [](T a, const T& b) { return T(a + b); });
}

// Σ block(begin, end) over the blocks of the same fixed split of [0, n) as deterministic_sum:
// for a per-point loop whose body should inline into its loop (a call per point can cost as
// much as the work), with a count or another sum whose order does not matter.
template <class T, class Block>
T deterministic_block_sum(std::size_t n, T zero, Block&& block) {
  return tbb::parallel_deterministic_reduce(
      tbb::blocked_range<std::size_t>(0, n, kSumGrain), zero,
      [&](const tbb::blocked_range<std::size_t>& r, T acc) { return T(acc + block(r.begin(), r.end())); },
      [](T a, const T& b) { return T(a + b); });
}

// deterministic_block_sum's result, bit for bit, with its blocks run by the static partitioner:
// the thread that sums a block is the one that owns those items in every per-point pass, so a
// pass over items in point order (the triangles, sorted by their lowest corner) reads and writes
// points in its own core's cache. The blocks are those of the fixed split (kSumGrain); their
// sums are added in its tree, left + right, after the pass.
template <class T, class Block>
T pinned_block_sum(std::size_t n, T zero, Block&& block) {
  std::vector<std::size_t> ends;  // each block's end, left to right
  const auto split = [&](const auto& self, std::size_t begin, std::size_t end) -> void {
    if (end - begin <= kSumGrain) return ends.push_back(end);
    const std::size_t middle = begin + (end - begin) / 2;  // tbb::blocked_range's split
    self(self, begin, middle);
    self(self, middle, end);
  };
  if (n == 0) return zero;
  split(split, 0, n);
  std::vector<T> sums(ends.size(), zero);
  tbb::parallel_for(
      tbb::blocked_range<std::size_t>(0, ends.size(), 1),
      [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t k = r.begin(); k != r.end(); ++k) sums[k] = T(zero + block(k == 0 ? 0 : ends[k - 1], ends[k]));
      },
      tbb::static_partitioner());
  std::size_t next = 0;
  const auto add = [&](const auto& self, std::size_t begin, std::size_t end) -> T {
    if (end - begin <= kSumGrain) return sums[next++];
    const std::size_t middle = begin + (end - begin) / 2;
    const T left = self(self, begin, middle);
    return T(left + self(self, middle, end));
  };
  return add(add, 0, n);
}

}  // namespace softlab::solver
