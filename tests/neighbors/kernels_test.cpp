// SPDX-License-Identifier: MIT
// The inner kernels of the cell-list backends, each SIMD kernel against its scalar twin and the
// standard library: the distance test, the list sort, the counting sort's prefix sum.
#include "neighbors/distance_kernels.hpp"
#include "neighbors/prefix_sum.hpp"
#include "neighbors/sort_kernels.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <limits>
#include <numeric>
#include <random>
#include <set>
#include <vector>

namespace softlab::neighbors {
namespace {

TEST(DistanceKernels, ScalarAndSimdAgree) {
  std::mt19937 rng(15);
  std::uniform_real_distribution<float> u(-1, 1);
  std::vector<float> x(1000), y(1000), z(1000);
  std::vector<Index> id(1000);
  for (std::size_t k = 0; k < 1000; ++k) {
    x[k] = u(rng);
    y[k] = u(rng);
    z[k] = u(rng);
    id[k] = static_cast<Index>(k);
  }
  x[5] = 0.5f;  // a tie at the radius
  y[5] = z[5] = 0.0f;
  const SoaView<float> s{x.data(), y.data(), z.data(), id.data()};
  for (std::size_t begin : {0, 3, 17}) {
    for (std::size_t end : {begin, begin + 1, begin + 15, std::size_t(1000)}) {
      std::vector<Index> a(1100), b(1100);
      const Index* ea = gather_scalar(s, begin, end, Vec3<float>(0, 0, 0), 0.25f, 7, a.data());
      const Index* eb = gather_candidates(s, begin, end, Vec3<float>(0, 0, 0), 0.25f, 7, b.data());
      ASSERT_EQ(ea - a.data(), eb - b.data());
      EXPECT_TRUE(std::equal(static_cast<const Index*>(a.data()), ea, static_cast<const Index*>(b.data())));
    }
  }
  std::printf("kernel ISA: %s\n", kKernelIsa);
}

// Both list sorts against std::sort, on every length through each register-count boundary of the
// bitonic network (16, 32, 64, 128) and past it, lists in random order, in place and into another buffer; nothing
// past the list's end is written.
TEST(SortKernels, MatchStdSortAtEveryLength) {
  std::mt19937 rng(16);
  for (std::ptrdiff_t k = 0; k <= 300; ++k) {
    for (int trial = 0; trial < 20; ++trial) {
      // Distinct indices (the contract): dense ones, or spread over the whole range.
      std::set<Index> distinct;
      while (distinct.size() < static_cast<std::size_t>(k))
        distinct.insert(static_cast<Index>(trial % 2 ? rng() : rng() % (2 * k + 1)));
      std::vector<Index> in(distinct.begin(), distinct.end());
      std::shuffle(in.begin(), in.end(), rng);
      if (trial == 2 && k > 0) in[0] = std::numeric_limits<Index>::max();  // the padding value
      std::vector<Index> expect = in;
      std::sort(expect.begin(), expect.end());
      constexpr Index kGuard = 0xABCDEF;
      std::vector<Index> scalar = in;
      scalar.push_back(kGuard);
      sort_small_scalar(scalar.data(), scalar.data() + k);
      std::vector<Index> into(static_cast<std::size_t>(k) + 1, kGuard);
      sort_small_into(in.data(), k, into.data());
      std::vector<Index> inplace = in;
      inplace.push_back(kGuard);
      sort_list(inplace.data(), inplace.data() + k);
      for (const auto* got : {&scalar, &into, &inplace}) {
        ASSERT_EQ(got->back(), kGuard) << "k = " << k;
        ASSERT_TRUE(std::equal(expect.begin(), expect.end(), got->begin())) << "k = " << k;
      }
    }
  }
  std::printf("sort kernel ISA: %s\n", kKernelIsa);
}

// The counting sort's prefix sum, both kernels against std::exclusive_scan: every length through
// and past a register (16), counts mostly zero with runs of empty cells (a body's grid), dense,
// and large enough to wrap an Index; the count of nonzero cells, and nothing past the end written.
TEST(PrefixSumKernels, MatchExclusiveScanAtEveryLength) {
  std::mt19937 rng(31);
  for (std::size_t m = 0; m <= 200; ++m) {
    for (int trial = 0; trial < 12; ++trial) {
      std::vector<Index> counts(m);
      for (auto& c : counts) {
        const auto r = static_cast<Index>(rng());
        c = trial % 3 == 0   ? r % 4                                    // dense
            : trial % 3 == 1 ? (r % 8 == 0 ? r % 7 : 0)                 // mostly empty
                             : (r % 16 < 2 ? 0x40000000u + r % 5 : 0);  // sums past 2^32
      }
      if (trial == 5) std::fill(counts.begin(), counts.begin() + static_cast<std::ptrdiff_t>(m / 2), 0u);
      std::vector<Index> expect(m);
      std::exclusive_scan(counts.begin(), counts.end(), expect.begin(), Index{0});
      const auto nonzero =
          static_cast<std::size_t>(std::count_if(counts.begin(), counts.end(), [](Index c) { return c != 0; }));
      constexpr Index kGuard = 0xABCDEF;
      std::vector<std::vector<Index>> got;
      std::vector<std::size_t> got_nonzero;
      const auto run = [&](auto&& kernel) {
        std::vector<Index> v = counts;
        v.push_back(kGuard);
        got_nonzero.push_back(kernel(v.data(), m));
        got.push_back(std::move(v));
      };
      run([](Index* c, std::size_t k) { return exclusive_prefix_sum_scalar(c, k); });
      run([](Index* c, std::size_t k) { return exclusive_prefix_sum(c, k); });
#if SOFTLAB_HAVE_AVX512
      run([](Index* c, std::size_t k) { return exclusive_prefix_sum_simd(c, k); });
#endif
      for (std::size_t k = 0; k < got.size(); ++k) {
        ASSERT_EQ(got[k].back(), kGuard) << "m = " << m << ", kernel " << k;
        ASSERT_TRUE(std::equal(expect.begin(), expect.end(), got[k].begin())) << "m = " << m << ", kernel " << k;
        ASSERT_EQ(got_nonzero[k], nonzero) << "m = " << m << ", kernel " << k;
      }
    }
  }
  std::printf("prefix sum kernel ISA: %s\n", kKernelIsa);
}

}  // namespace
}  // namespace softlab::neighbors
