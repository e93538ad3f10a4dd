// image_metrics.cpp: relMSE and MSE of known differences, block agreement of images that
// differ by a known factor, and size mismatches refused.
#include "bench/image_metrics.h"

#include <gtest/gtest.h>

#include "core/error.h"

namespace ot::bench {
namespace {

Image filled(int w, int h, vec3 c) {
  Image img(w, h);
  for (vec3& p : img.pixels) p = c;
  return img;
}

TEST(ImageMetrics, ErrorsOfAKnownOffset) {
  Image ref = filled(4, 4, vec3(1.0f)), x = filled(4, 4, vec3(1.5f));
  EXPECT_NEAR(mse(x, ref), 0.25, 1e-12);
  EXPECT_NEAR(rel_mse(x, ref), 0.25 / 1.01, 1e-12);
  EXPECT_EQ(mse(ref, ref), 0.0);
  // Dark pixels weigh through the 0.01 term, not by dividing by zero.
  EXPECT_NEAR(rel_mse(filled(2, 2, vec3(0.1f)), filled(2, 2, vec3(0.0f))), 1.0, 1e-6);
}

TEST(ImageMetrics, BlockAgreementOfImagesTwoPercentApart) {
  Image a = filled(32, 16, vec3(1.02f)), b = filled(32, 16, vec3(1.0f));
  b.at(0, 0) = vec3(0.0f);  // one pixel of one block: that block differs by about 1/64
  Agreement g = block_agreement(a, b);
  EXPECT_EQ(g.blocks, 8);
  EXPECT_NEAR(g.median, 0.02 / 1.01, 1e-6);
  EXPECT_GT(g.p95, g.median);
  EXPECT_GT(g.mean, 0.0);
  // Black blocks do not count.
  EXPECT_EQ(block_agreement(filled(8, 8, vec3(0.0f)), filled(8, 8, vec3(0.0f))).blocks, 0);
}

TEST(ImageMetrics, SizesMustMatch) {
  EXPECT_THROW(mse(Image(2, 2), Image(2, 3)), Error);
  EXPECT_THROW(block_agreement(Image(2, 2), Image(3, 2)), Error);
  EXPECT_EQ(mean_image(filled(1, 1, vec3(1.0f)), filled(1, 1, vec3(3.0f))).pixels[0], vec3(2.0f));
}

}  // namespace
}  // namespace ot::bench
