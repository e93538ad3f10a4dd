// sampler.glsl: Sobol's second dimension, the (0,2)-net of every aligned block of 2^k
// samples in each 2D pair at every bounce, 1D stratification, uniformity by chi-square,
// independence of dimensions, pixels and seeds, and the independent sampler as the PCG stream.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <vector>

#include "shaders/kernels.h"

namespace ot::glsl {
namespace {

Functions f;

// The dimensions the path tracer asks for at bounces 0 and 7.
const uint kDims2[] = {OT_DIM_PIXEL,
                       OT_DIM_LENS,
                       f.bounce_dim(0u, OT_DIM_LIGHT),
                       f.bounce_dim(0u, OT_DIM_BSDF),
                       f.bounce_dim(7u, OT_DIM_LIGHT),
                       f.bounce_dim(7u, OT_DIM_BSDF)};
const uint kDims1[] = {f.bounce_dim(0u, OT_DIM_LIGHT_PICK), f.bounce_dim(0u, OT_DIM_RR),
                       f.bounce_dim(7u, OT_DIM_BSDF_LOBE), f.bounce_dim(7u, OT_DIM_RR)};

Functions::Sampler at(uint seed, uint pixel, uint index) { return f.sampler_start(seed, pixel, index); }

// Sobol's second dimension from its direction numbers (primitive polynomial x + 1, m = 1):
// v_1 = 1/2, v_k = v_{k-1} xor (v_{k-1} >> 1).
uint sobol1_by_direction_numbers(uint i) {
  uint v = 1u << 31, x = 0u;
  for (int k = 0; k < 32; ++k, v ^= v >> 1) {
    if ((i >> k) & 1u) x ^= v;
  }
  return x;
}

TEST(Sampler, SecondSobolDimensionMatchesItsDirectionNumbers) {
  for (uint i = 0; i < 70000; ++i)
    ASSERT_EQ(bitfieldReverse(f.sobol1_reversed(i)), sobol1_by_direction_numbers(i)) << i;
  for (uint i : {0xFFFFFFFFu, 0x80000000u, 0x12345678u, 0xDEADBEEFu})
    EXPECT_EQ(bitfieldReverse(f.sobol1_reversed(i)), sobol1_by_direction_numbers(i));
}

// One point in each of the 2^a x 2^(k-a) cells, for every a: a (0,k,2)-net.
bool is_net(const std::vector<vec2>& points, int k) {
  for (int a = 0; a <= k; ++a) {
    std::set<std::pair<int, int>> cells;
    for (vec2 p : points) cells.emplace(int(std::ldexp(p.x, a)), int(std::ldexp(p.y, k - a)));
    if (cells.size() != points.size()) return false;
  }
  return true;
}

TEST(Sampler, EveryAlignedBlockOfTwoToTheKSamplesIsANet) {
  for (uint pixel : {0u, 1u, 12345u}) {
    for (uint dim : kDims2) {
      for (int k = 0; k <= 10; ++k) {
        for (uint block : {0u, 1u, 5u}) {
          std::vector<vec2> points;
          const uint n = 1u << k;
          for (uint i = block * n; i < (block + 1) * n; ++i) {
            Functions::Sampler s = at(3u, pixel, i);
            points.push_back(f.sampler_2d(s, dim));
          }
          ASSERT_TRUE(is_net(points, k)) << "pixel " << pixel << " dim " << dim << " 2^" << k << " block " << block;
        }
      }
    }
  }
}

TEST(Sampler, OneDimensionalRequestsAreStratified) {
  for (uint dim : kDims1) {
    for (int k = 0; k <= 12; ++k) {
      std::set<int> strata;
      for (uint i = 0; i < (1u << k); ++i) {
        Functions::Sampler s = at(9u, 77u, i);
        float u = f.sampler_1d(s, dim);
        ASSERT_GE(u, 0.0f);
        ASSERT_LT(u, 1.0f);
        strata.insert(int(std::ldexp(u, k)));
      }
      EXPECT_EQ(strata.size(), std::size_t(1) << k) << "dim " << dim;
    }
  }
}

// Across pixels (one sample each) a 2D pair is uniform: 16x16 bins, chi-square at p = 0.001.
TEST(Sampler, TwoDimensionalPairsAreUniformAcrossPixels) {
  const int n = 64000, bins = 16;
  for (uint dim : kDims2) {
    std::vector<int> count(bins * bins, 0);
    for (int p = 0; p < n; ++p) {
      Functions::Sampler s = at(1u, uint(p), 3u);
      vec2 u = f.sampler_2d(s, dim);
      ++count[int(u.y * bins) * bins + int(u.x * bins)];
    }
    double chi2 = 0.0, e = double(n) / (bins * bins);
    for (int c : count) chi2 += (c - e) * (c - e) / e;
    EXPECT_LT(chi2, 330.5) << "dim " << dim;  // 255 degrees of freedom, p = 0.001
  }
}

double correlation(const std::vector<double>& a, const std::vector<double>& b) {
  double ma = 0, mb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) ma += a[i], mb += b[i];
  ma /= double(a.size());
  mb /= double(b.size());
  double sab = 0, saa = 0, sbb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
  }
  return sab / std::sqrt(saa * sbb);
}

// Within one pixel, different dimensions are different randomizations of the sequence:
// their samples do not move together (as unshuffled Sobol pairs would, in lock step).
TEST(Sampler, DimensionsOfOnePixelAreUncorrelated) {
  const int n = 4096;
  std::vector<std::vector<double>> xs(std::size(kDims2));
  for (int i = 0; i < n; ++i) {
    for (std::size_t d = 0; d < std::size(kDims2); ++d) {
      Functions::Sampler s = at(5u, 4242u, uint(i));
      xs[d].push_back(double(f.sampler_2d(s, kDims2[d]).x));
    }
  }
  for (std::size_t a = 0; a < xs.size(); ++a)
    for (std::size_t b = a + 1; b < xs.size(); ++b)
      EXPECT_LT(std::abs(correlation(xs[a], xs[b])), 4.0 / std::sqrt(double(n))) << a << " " << b;
}

TEST(Sampler, SameSeedSameBitsOtherSeedsOtherRandomizations) {
  const uint dim = f.bounce_dim(2u, OT_DIM_BSDF);
  Functions::Sampler a = at(11u, 99u, 7u), b = at(11u, 99u, 7u), c = at(12u, 99u, 7u), d = at(11u, 100u, 7u);
  EXPECT_EQ(f.sampler_2d(a, dim), f.sampler_2d(b, dim));
  EXPECT_NE(f.sampler_2d(a, dim), f.sampler_2d(c, dim));
  EXPECT_NE(f.sampler_2d(a, dim), f.sampler_2d(d, dim));
  // Neighbouring seeds at one pixel and index: their points are as uncorrelated as random ones.
  std::vector<double> x, y;
  for (uint seed = 0; seed < 2048; ++seed) {
    Functions::Sampler s = at(seed, 5u, 0u);
    x.push_back(double(f.sampler_2d(s, dim).x));
    Functions::Sampler t = at(seed + 1u, 5u, 0u);
    y.push_back(double(f.sampler_2d(t, dim).x));
  }
  EXPECT_LT(std::abs(correlation(x, y)), 4.0 / std::sqrt(2048.0));
}

TEST(Sampler, IndependentSamplerIsThePcgStream) {
  Functions::Sampler s = at(3u, 17u, 5u);
  uint state = f.rng_init(3u, 17u, 5u);
  for (int i = 0; i < 8; ++i) {
    EXPECT_EQ(f.independent_1d(s), f.rng_next(state));
    EXPECT_EQ(f.independent_2d(s), f.rng_next2(state));
  }
}

}  // namespace
}  // namespace ot::glsl
