// Fills CSR neighbour lists in parallel without write conflicts: each block of points writes its
// lists to its own buffer, then the buffers are joined in block order. The result does not depend
// on the thread count.
#pragma once

#include "solver/types.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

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

}  // namespace softlab::neighbors
