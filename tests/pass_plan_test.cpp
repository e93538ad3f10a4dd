// pass_plan.cpp: passes grow to about kPassSeconds (doubling at most, 64 samples at most),
// tiles shrink on a slow device until one takes about kTileSeconds, and on a fast one stay
// whole and go in batches of about that long.
#include <gtest/gtest.h>

#include "render/pass_plan.h"

namespace ot {
namespace {

// The plan after a pass of `samples` over `pixels` pixels at `per_sample` seconds each.
PassPlan after(int samples, double pixels, double per_sample, int most_tile = 256) {
  return next_pass({samples, most_tile, 1}, pixels, per_sample * samples * pixels, most_tile);
}

TEST(PassPlan, WithoutATimeTheSamplesDouble) {
  const PassPlan p = next_pass({3, 128, 4}, 0.0, 0.0, 256);
  EXPECT_EQ(p.samples, 6);
  EXPECT_EQ(p.tile, 128);
  EXPECT_EQ(p.batch, 4);
  EXPECT_EQ(next_pass({40, 256, 1}, 1e4, 0.0, 256).samples, kMostPassSamples);
}

TEST(PassPlan, AFastDeviceKeepsWholeTilesInBatches) {
  const PassPlan p = after(4, 1e6, 1e-9);  // a 1000 x 1000 image at a thousand million samples a second
  EXPECT_EQ(p.samples, 8);                 // doubling at most
  EXPECT_EQ(p.tile, 256);
  const double tile_seconds = 1e-9 * 8 * 256 * 256;
  EXPECT_EQ(p.batch, static_cast<int>(kTileSeconds / tile_seconds));
  EXPECT_EQ(after(32, 1e6, 1e-9).samples, kMostPassSamples);
}

TEST(PassPlan, ASlowDeviceGetsSmallerTilesOfAboutTheTileTime) {
  const PassPlan p = after(16, 9e4, 1.5e-6);  // llvmpipe's dragon at 300 x 300
  EXPECT_EQ(p.samples, 32);
  EXPECT_EQ(p.batch, 1);
  EXPECT_EQ(p.tile % 8, 0);
  const double tile_seconds = 1.5e-6 * p.samples * p.tile * p.tile;
  EXPECT_LE(tile_seconds, kTileSeconds);
  EXPECT_GT(tile_seconds, 0.5 * kTileSeconds);
  EXPECT_NEAR(p.samples * 1.5e-6 * 9e4, kPassSeconds, 0.2 * kPassSeconds);  // about the pass time
}

TEST(PassPlan, AHopelessDeviceTracesOneSampleInTheSmallestTiles) {
  const PassPlan p = after(1, 1e6, 1e-3);
  EXPECT_EQ(p.samples, 1);
  EXPECT_EQ(p.tile, kLeastTile);
  EXPECT_EQ(p.batch, 1);
  EXPECT_EQ(after(1, 1e6, 1e-3, 16).tile, 16);  // never above the job's --tile
}

}  // namespace
}  // namespace ot
