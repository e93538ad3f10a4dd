// The viewer's tile batches (viewer/tile_plan.h): one tile before anything is measured,
// batches of a quarter of the frame's pixels, never past the pass's last tile, and a stop
// once the next tile would pass the budget or the time is up, though never before the
// frame's first batch.
#include <gtest/gtest.h>

#include "viewer/tile_plan.h"

namespace ot::viewer {
namespace {

FrameTiles frame(std::uint64_t allowed, std::uint64_t pixels = 0, int tiles = 0) {
  return FrameTiles{allowed, 0.030, pixels, tiles};
}

TEST(ViewerTilePlan, UnmeasuredTracesOneTile) {
  EXPECT_EQ(next_tile_batch(frame(0), 32, 100, 0.0), 1);
  EXPECT_EQ(next_tile_batch(frame(0, 5000, 3), 32, 100, 1.0), 1);
}

TEST(ViewerTilePlan, BatchesOfAQuarterOfTheFramesPixels) {
  // 32x32 tiles (1024 pixels) in a frame of 40960: batches of 10 while they fit.
  EXPECT_EQ(next_tile_batch(frame(40960), 32, 100, 0.0), 10);
  EXPECT_EQ(next_tile_batch(frame(40960, 10240, 10), 32, 100, 0.001), 10);
  EXPECT_EQ(next_tile_batch(frame(40960, 36864, 36), 32, 100, 0.001), 4) << "only what still fits";
  EXPECT_EQ(next_tile_batch(frame(40960), 32, 3, 0.0), 3) << "the pass's last tiles";
  EXPECT_EQ(next_tile_batch(frame(2048), 32, 100, 0.0), 1) << "at least one tile";
}

TEST(ViewerTilePlan, StopsAtThePixelsOrTheTime) {
  EXPECT_EQ(next_tile_batch(frame(40960, 40000, 39), 32, 100, 0.001), 0);
  EXPECT_EQ(next_tile_batch(frame(40960, 10240, 10), 32, 100, 0.030), 0);
  EXPECT_EQ(next_tile_batch(frame(40960, 10240, 10), 32, 100, 0.029), 10);
}

TEST(ViewerTilePlan, TheFirstBatchAlwaysRuns) {
  // A tile larger than the whole budget, late: the frame still traces one.
  EXPECT_EQ(next_tile_batch(frame(1000), 64, 100, 1.0), 1);
  EXPECT_EQ(next_tile_batch(frame(1000, 4096, 1), 64, 100, 0.0), 0);
}

}  // namespace
}  // namespace ot::viewer
