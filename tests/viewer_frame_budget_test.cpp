// The viewer's frame budget (viewer/frame_budget.h): frames trace no more than the budget
// allows, tiles shrink until one fits well inside it and grow while many do, and the
// resolution while moving is the finest whose pass fits one frame.
#include <gtest/gtest.h>

#include "viewer/frame_budget.h"

namespace ot::viewer {
namespace {

BudgetSettings settings() {
  BudgetSettings s;
  s.frame_seconds = 0.030;
  s.moving_seconds = 0.030;
  s.first_tile = 32;
  s.min_tile = 8;
  s.max_tile = 256;
  return s;
}

TEST(ViewerBudget, UnmeasuredTracesOneSmallTile) {
  FrameBudget b(settings());
  EXPECT_FALSE(b.measured());
  EXPECT_EQ(b.frame_pixels(), 0u);
  EXPECT_EQ(b.next_tile(256), 32);
  EXPECT_EQ(b.preview_divisor(600, 600, 1), 1);
}

TEST(ViewerBudget, FramePixelsFitTheBudget) {
  FrameBudget b(settings());
  b.record(10000, 0.010);  // 1 microsecond per pixel
  EXPECT_DOUBLE_EQ(b.seconds_per_pixel(), 1e-6);
  EXPECT_EQ(b.frame_pixels(), 30000u);
  EXPECT_NEAR(b.pass_seconds(600, 600), 0.36, 1e-9);
}

TEST(ViewerBudget, IgnoresEmptyMeasurements) {
  FrameBudget b(settings());
  b.record(0, 1.0);
  EXPECT_FALSE(b.measured());
  b.record(100, -1.0);
  EXPECT_FALSE(b.measured());
}

TEST(ViewerBudget, FollowsRisesFasterThanFalls) {
  FrameBudget up(settings()), down(settings());
  up.record(1000, 0.001);
  down.record(1000, 0.001);
  up.record(1000, 0.003);    // 3 us per pixel
  down.record(3000, 0.001);  // 1/3 us per pixel
  const double rise = up.seconds_per_pixel() - 1e-6, fall = 1e-6 - down.seconds_per_pixel();
  EXPECT_NEAR(rise / 2e-6, 0.5, 1e-9);
  EXPECT_NEAR(fall / (2e-6 / 3.0), 0.2, 1e-9);
}

TEST(ViewerBudget, TilesShrinkUntilOneTakesAtMostHalfTheBudget) {
  FrameBudget b(settings());
  b.record(1, 20e-6);  // 20 us per pixel: a 64 x 64 tile takes 82 ms
  const int t = b.next_tile(64);
  EXPECT_EQ(t, 16);  // 5.1 ms; 32 x 32 would take 20.5 ms, more than 15
  EXPECT_LE(b.seconds_per_pixel() * t * t, 0.5 * settings().frame_seconds);
  b.record(1, 1.0);  // hopeless: the smallest tile
  EXPECT_EQ(b.next_tile(t), 8);
}

TEST(ViewerBudget, TilesGrowWhileFourFitAndThenStay) {
  FrameBudget b(settings());
  b.record(1000000, 0.001);  // 1 ns per pixel: even 256 x 256 takes 66 us
  EXPECT_EQ(b.next_tile(8), 256);
  FrameBudget m(settings());
  m.record(1, 1e-6);  // 1 us per pixel
  // 64 x 64 = 4.1 ms: four of 128 x 128 (65.5 ms) do not fit, and 4.1 ms is under 15 ms.
  EXPECT_EQ(m.next_tile(64), 64);
  EXPECT_EQ(m.next_tile(m.next_tile(64)), 64);  // stable
  // From 16 it grows while four tiles of the doubled edge fit in 30 ms: to 32 (4 x 1 ms),
  // to 64 (4 x 4.1 ms), not to 128 (4 x 16.4 ms).
  EXPECT_EQ(m.next_tile(16), 64);
}

TEST(ViewerBudget, PreviewDivisorIsTheFinestThatFits) {
  FrameBudget b(settings());
  b.record(1, 1e-6);  // a 600 x 600 pass takes 360 ms
  // 600/4 = 150: 22.5 ms fits 30 ms; 600/3 = 200: 40 ms does not.
  EXPECT_EQ(b.preview_divisor(600, 600, 1), 4);
  EXPECT_EQ(b.preview_divisor(600, 600, 4), 4);  // kept while it fits
  // From a coarse divisor it goes finer only to one that fits half the budget: 1/6 -> 100 x
  // 100 (10 ms) fits 15 ms, 1/4 (22.5 ms) does not.
  EXPECT_EQ(b.preview_divisor(600, 600, 8), 6);
  FrameBudget fast(settings());
  fast.record(1000, 1e-6);  // 1 ns per pixel: full resolution fits
  EXPECT_EQ(fast.preview_divisor(600, 600, 4), 1);
  FrameBudget slow(settings());
  slow.record(1, 1.0);  // nothing fits: the coarsest
  EXPECT_EQ(slow.preview_divisor(600, 600, 1), kPreviewDivisors[std::size(kPreviewDivisors) - 1]);
}

TEST(ViewerBudget, MovingViewsUseTheirOwnBudget) {
  BudgetSettings s = settings();
  s.moving_seconds = 0.010;
  FrameBudget b(s);
  b.record(1, 1e-6);
  // 600/6 = 100: 10 ms fits 10 ms; 600/4 (22.5 ms) fits the frame budget but not this one.
  EXPECT_EQ(b.preview_divisor(600, 600, 1), 6);
  EXPECT_EQ(b.frame_pixels(), 30000u);  // refining still uses the frame budget
}

TEST(ViewerBudget, StillViewsSharpenInHalvingSteps) {
  std::vector<int> steps;
  for (int d = 16; d > 1; d = FrameBudget::refine_divisor(d)) steps.push_back(d);
  EXPECT_EQ(steps, (std::vector<int>{16, 8, 4, 2}));
  EXPECT_EQ(FrameBudget::refine_divisor(12), 6);
  EXPECT_EQ(FrameBudget::refine_divisor(6), 3);
  EXPECT_EQ(FrameBudget::refine_divisor(3), 1);
  EXPECT_EQ(FrameBudget::refine_divisor(1), 1);
}

}  // namespace
}  // namespace ot::viewer
