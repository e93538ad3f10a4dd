// rng.glsl: uniform in [0, 1), deterministic, independent across pixels and samples.
#include <gtest/gtest.h>

#include <set>

#include "shaders/kernels.h"

namespace ot::glsl {
namespace {

Functions f;

TEST(Rng, UniformOnUnitInterval) {
  uint state = f.rng_init(0u, 0u, 0u);
  const int n = 100000, bins = 100;
  std::vector<int> count(bins, 0);
  double mean = 0.0;
  for (int i = 0; i < n; ++i) {
    float x = f.rng_next(state);
    ASSERT_GE(x, 0.0f);
    ASSERT_LT(x, 1.0f);
    mean += static_cast<double>(x);
    ++count[static_cast<int>(x * bins)];
  }
  EXPECT_NEAR(mean / n, 0.5, 0.005);
  double chi2 = 0.0;
  for (int c : count) chi2 += (c - n / double(bins)) * (c - n / double(bins)) / (n / double(bins));
  EXPECT_LT(chi2, 148.2);  // 99 degrees of freedom, p = 0.001
}

TEST(Rng, DeterministicPerSeedPixelSample) {
  uint a = f.rng_init(42u, 1234u, 7u), b = f.rng_init(42u, 1234u, 7u);
  for (int i = 0; i < 16; ++i) EXPECT_EQ(f.rng_next(a), f.rng_next(b));
}

TEST(Rng, StreamsDifferAcrossPixelsSamplesAndSeeds) {
  std::set<uint> starts;
  for (uint seed = 0; seed < 4; ++seed) {
    for (uint pixel = 0; pixel < 256; ++pixel) {
      for (uint sample = 0; sample < 64; ++sample) starts.insert(f.rng_init(seed, pixel, sample));
    }
  }
  // 65536 streams; a 32-bit hash may collide a little, but not much.
  EXPECT_GT(starts.size(), 65536u - 8u);
}

TEST(Rng, NeighbouringPixelsAreUncorrelated) {
  // Correlation between the first number of pixel p and of pixel p + 1, same sample.
  const int n = 50000;
  double sx = 0, sy = 0, sxy = 0, sxx = 0, syy = 0;
  for (int p = 0; p < n; ++p) {
    uint a = f.rng_init(3u, uint(p), 9u), b = f.rng_init(3u, uint(p + 1), 9u);
    double x = static_cast<double>(f.rng_next(a)), y = static_cast<double>(f.rng_next(b));
    sx += x, sy += y, sxy += x * y, sxx += x * x, syy += y * y;
  }
  double cov = sxy / n - (sx / n) * (sy / n);
  double corr = cov / std::sqrt((sxx / n - sx * sx / n / n) * (syy / n - sy * sy / n / n));
  EXPECT_LT(std::abs(corr), 0.02);
}

}  // namespace
}  // namespace ot::glsl
