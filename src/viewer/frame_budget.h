// How much to trace per frame so that the window stays responsive: from the measured cost
// of a pixel sample, the pixels one frame may trace within its time budget, the tile edge
// for the next pass (smaller while one tile would take more than half the budget, larger
// while many fit, so that no dispatch blocks input for long), and the resolution divisor while
// the user drags or flies (the smallest for which a whole pass fits one frame), and back
// to full resolution in steps once the view is still.
// Pure arithmetic on measurements, so the tests can drive it.
#pragma once
#include <cstdint>

namespace ot::viewer {

struct BudgetSettings {
  double frame_seconds = 0.030;   // tracing per frame while refining
  double moving_seconds = 0.018;  // a whole preview pass per frame while the view moves
  int first_tile = 32;            // before anything is measured
  int min_tile = 8;
  int max_tile = 256;
};

inline constexpr int kPreviewDivisors[] = {1, 2, 3, 4, 6, 8, 12, 16};

class FrameBudget {
public:
  explicit FrameBudget(BudgetSettings settings = {}) : settings_(settings) {}

  // A frame traced `pixels` pixel samples in `seconds` (GPU work finished).
  void record(std::uint64_t pixels, double seconds);
  bool measured() const { return per_pixel_ > 0.0; }
  double seconds_per_pixel() const { return per_pixel_; }
  const BudgetSettings& settings() const { return settings_; }

  // Pixel samples one frame may trace; 0 until something was measured (trace one tile).
  std::uint64_t frame_pixels() const;
  // The tile edge for the next pass, given the current one.
  int next_tile(int tile) const;
  // The resolution divisor while interacting with a width x height view, for which a pass
  // fits moving_seconds; `current` is kept while it fits, and made finer only when a
  // finer one fits with room to spare.
  int preview_divisor(int width, int height, int current) const;
  // The next step once the view is still and a pass at divisor d is complete: the coarsest
  // listed divisor at most d / 2 (16, 8, 4, 2, 1; 6, 3, 1), so the picture sharpens in a
  // few whole passes rather than tile by tile over a blurred one.
  static int refine_divisor(int d);
  // Seconds one pass at width x height is expected to take (0 until measured).
  double pass_seconds(int width, int height) const;

private:
  BudgetSettings settings_;
  double per_pixel_ = 0.0;
};

}  // namespace ot::viewer
