// group_order.cpp: the stride makes work group ids a permutation of the rows, and each
// thread's contiguous run of ids (as llvmpipe hands them out) spreads over the whole tile.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "render/group_order.h"

namespace ot {
namespace {

TEST(GroupOrder, StrideGivesAPermutation) {
  for (std::uint32_t n = 1; n <= 600; ++n) {
    const std::uint32_t s = group_stride(n);
    std::vector<bool> seen(n, false);
    for (std::uint32_t i = 0; i < n; ++i) seen[(i * s) % n] = true;
    EXPECT_TRUE(std::all_of(seen.begin(), seen.end(), [](bool b) { return b; })) << n;
  }
  EXPECT_EQ(group_stride(65536), 1u);  // i * stride would overflow 32 bits
}

// Rows of a tile run by T threads, each taking ids [t n / T, (t + 1) n / T): every thread's
// rows have their mean near the tile's middle (in image order the first thread's would be
// at a quarter of the height, for T = 2).
TEST(GroupOrder, EachThreadsRunSpreadsOverTheTile) {
  for (std::uint32_t n : {8u, 19u, 32u, 38u, 64u, 100u, 257u}) {
    const std::uint32_t s = group_stride(n);
    for (std::uint32_t threads : {2u, 4u}) {
      for (std::uint32_t t = 0; t < threads; ++t) {
        double sum = 0.0;
        const std::uint32_t begin = t * n / threads, end = (t + 1) * n / threads;
        for (std::uint32_t i = begin; i < end; ++i) sum += (i * s) % n;
        const double mean = sum / (end - begin);
        EXPECT_NEAR(mean, (n - 1) / 2.0, 0.15 * n) << n << " rows, thread " << t << " of " << threads;
      }
    }
  }
}

}  // namespace
}  // namespace ot
