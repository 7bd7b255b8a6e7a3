// SPDX-License-Identifier: MIT
#include "neighbors/csr_builder.hpp"

namespace softlab::neighbors {

// Out of line: inlined into build(), this pass changed how the compiler inlined the kd-tree's
// search into its fill (+2.9 % instructions at 100,000 points).
void OrderedCsrBuilder::place_lists(std::size_t n, Csr& out, bool pinned) {
  // The prefix sum runs in two passes over fixed blocks of points (each block's total, then each
  // block's offsets from the totals before it), in the same shares per thread as the copy. With
  // work stealing (tbb::parallel_scan) one thread read most of the slots, and the next fill paid
  // for every line of slots the other thread then wrote: at 40,962 body points on 2 threads, the
  // second thread's fill took 1.65 ms against the first's 1.39, and 1.40 with this prefix
  // (timers in a scratch build).
  out.offsets.resize(n + 1);
  out.offsets[0] = 0;
  const std::size_t prefix_blocks = (n + kPrefixBlock - 1) / kPrefixBlock;
  block_total_.assign(prefix_blocks + 1, 0);
  const auto for_each_prefix_block = [&](auto&& body) {
    const auto blocks_of = [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t b = r.begin(); b != r.end(); ++b) body(b, b * kPrefixBlock, std::min(n, (b + 1) * kPrefixBlock));
    };
    if (pinned)
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, prefix_blocks), blocks_of, tbb::static_partitioner());
    else
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, prefix_blocks), blocks_of);
  };
  for_each_prefix_block([&](std::size_t b, std::size_t lo, std::size_t hi) {
    std::size_t sum = 0;
    for (std::size_t i = lo; i != hi; ++i) sum += slots_[i].count;
    block_total_[b + 1] = sum;
  });
  for (std::size_t b = 0; b < prefix_blocks; ++b) block_total_[b + 1] += block_total_[b];
  for_each_prefix_block([&](std::size_t b, std::size_t lo, std::size_t hi) {
    std::size_t sum = block_total_[b];
    for (std::size_t i = lo; i != hi; ++i) {
      sum += slots_[i].count;
      out.offsets[i + 1] = static_cast<Index>(sum);
    }
  });
  const std::size_t total = block_total_[prefix_blocks];
  if (total > std::numeric_limits<Index>::max())
    throw InputError("neighbour lists hold more than 2^32 entries; use a smaller radius");
  if (total > out.items.capacity()) {  // regrow with headroom, without copying the old lists
    out.items = {};
    out.items.reserve(total + total / 8);
  }
  out.items.resize(total);
  for_each_prefix_block([&](std::size_t, std::size_t lo, std::size_t hi) {
    for (std::size_t i = lo; i != hi; ++i) {
      const Slot& slot = slots_[i];
      const Index* src = buffers_[slot.block].data.get() + slot.offset;
      std::copy(src, src + slot.count, out.items.data() + out.offsets[i]);
    }
  });
}

}  // namespace softlab::neighbors
