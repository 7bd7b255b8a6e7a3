// SPDX-License-Identifier: MIT
// Filling CSR neighbour lists in parallel without write conflicts. Both builders below give
// results that do not depend on the thread count.
//
//   build_csr_parallel: lists computed in the caller's point order; each block of points
//     writes its lists to its own buffer, then the buffers are joined in block order.
//   OrderedCsrBuilder: lists computed in another order (cell order, a tree's leaf order), so
//     that consecutive queries touch the same memory; each list is sorted into its block's
//     buffer, a slot per point records where, and a last pass copies the lists into the
//     caller's order. Its buffers are kept between calls: at a million points they are 100+ MB,
//     and allocating them anew would page-fault them in every frame. When the caller's order
//     runs the way the other order does (a body's points in cell order, solver/mesh/
//     point_order.hpp), the fill, the offsets and the copy can each give every thread one
//     contiguous share (`pinned`, the static partitioner): the thread that fills a share of lists
//     is then the one that copies them into place and reads them next, and the lists and their
//     slots stay in its core's cache.
#pragma once

#include "core/types.hpp"
#include "neighbors/sort_kernels.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>

#include <algorithm>
#include <limits>
#include <memory>
#include <span>
#include <vector>

namespace softlab::neighbors {

// `gather(i, out)` appends the sorted neighbours of point i to `out`.
template <class Gather>
void build_csr_parallel(std::size_t n, Csr& csr, Gather&& gather, std::size_t grain = 256) {
  const std::size_t blocks = (n + grain - 1) / grain;
  std::vector<std::vector<Index>> buffers(blocks);
  csr.offsets.assign(n + 1, 0);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, blocks), [&](const auto& r) {
    for (std::size_t b = r.begin(); b != r.end(); ++b) {
      std::vector<Index>& buf = buffers[b];
      const std::size_t lo = b * grain, hi = std::min(n, lo + grain);
      for (std::size_t i = lo; i < hi; ++i) {
        gather(i, buf);
        csr.offsets[i + 1] = static_cast<Index>(buf.size());  // block-local end, fixed below
      }
    }
  });
  std::size_t total = 0;
  std::vector<std::size_t> block_start(blocks);
  for (std::size_t b = 0; b < blocks; ++b) {
    block_start[b] = total;
    total += buffers[b].size();
  }
  if (total > std::numeric_limits<Index>::max())
    throw InputError("neighbour lists hold more than 2^32 entries; use a smaller radius");
  csr.items.resize(total);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, blocks), [&](const auto& r) {
    for (std::size_t b = r.begin(); b != r.end(); ++b) {
      const std::size_t lo = b * grain, hi = std::min(n, lo + grain);
      for (std::size_t i = lo; i < hi; ++i)
        csr.offsets[i + 1] = static_cast<Index>(csr.offsets[i + 1] + block_start[b]);
      std::copy(buffers[b].begin(), buffers[b].end(), csr.items.begin() + static_cast<std::ptrdiff_t>(block_start[b]));
    }
  });
}

class OrderedCsrBuilder {
  struct Buffer {  // grows without zero-filling
    std::unique_ptr<Index[]> data;
    std::size_t size = 0, capacity = 0;
    Index* room(std::size_t k) {  // space for k more entries at data + size
      if (size + k > capacity) {
        const std::size_t grown = std::max(2 * capacity, size + k + 1024);
        auto bigger = std::make_unique_for_overwrite<Index[]>(grown);
        std::copy(data.get(), data.get() + size, bigger.get());
        data = std::move(bigger);
        capacity = grown;
      }
      return data.get() + size;
    }
  };
  struct Slot {  // where one point's list lies: block buffer, offset in it, length
    Index block, offset, count;
  };

 public:
  static constexpr std::size_t kBlock = 512;         // positions per task
  static constexpr std::size_t kPrefixBlock = 4096;  // points per task of the offsets and the copy

  // Receives the lists of one block of positions, in any order of points.
  class Writer {
   public:
    // Records point `id`'s neighbours [first, last) (distinct, in any order), sorted into the
    // block's buffer. Not thread-safe: one writer per block, used by one task.
    void add(Index id, const Index* first, const Index* last) {
      const auto k = static_cast<std::size_t>(last - first);
      sort_small_into(first, static_cast<std::ptrdiff_t>(k), buf_.room(k));
      slots_[id] = {block_, static_cast<Index>(buf_.size), static_cast<Index>(k)};
      buf_.size += k;
    }

   private:
    friend class OrderedCsrBuilder;
    Writer(Buffer& buf, Slot* slots, Index block) : buf_(buf), slots_(slots), block_(block) {}
    Buffer& buf_;
    Slot* slots_;
    Index block_;
  };

  // `fill(lo, hi, writer)` adds the list of every point whose position is in [lo, hi) (of
  // 0 … n − 1; a block of at most kBlock positions), each point exactly once over all blocks.
  // `pinned`: the positions run the way the caller's order does, so the fill, the offsets and the
  // copy give each thread one contiguous share (the static partitioner, see above); otherwise
  // the fill is balanced by work stealing (a tree's leaves cost unevenly).
  template <class Fill>
  void build(std::size_t n, Csr& out, Fill&& fill, bool pinned = false) {
    const std::size_t blocks = (n + kBlock - 1) / kBlock;
    buffers_.resize(blocks);
    for (auto& b : buffers_) b.size = 0;
    slots_.resize(n);
    const auto fill_blocks = [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t b = r.begin(); b != r.end(); ++b) {
        Writer w(buffers_[b], slots_.data(), static_cast<Index>(b));
        fill(b * kBlock, std::min(n, (b + 1) * kBlock), w);
      }
    };
    if (pinned)
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, blocks), fill_blocks, tbb::static_partitioner());
    else
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, blocks), fill_blocks);
    place_lists(n, out, pinned);
  }

  [[nodiscard]] std::size_t memory_bytes() const {
    std::size_t bytes = slots_.capacity() * sizeof(Slot) + block_total_.capacity() * sizeof(std::size_t);
    for (const auto& b : buffers_) bytes += b.capacity * sizeof(Index);
    return bytes;
  }

 private:
  // Offsets in the caller's order, then each list copied there from its block's buffer.
  void place_lists(std::size_t n, Csr& out, bool pinned);

  std::vector<Buffer> buffers_;
  std::vector<Slot> slots_;               // per caller's index
  std::vector<std::size_t> block_total_;  // lists' length before each prefix block
};

}  // namespace softlab::neighbors
