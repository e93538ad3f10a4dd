#include "viewer/frame_budget.h"

#include <algorithm>
#include <iterator>

namespace ot::viewer {

void FrameBudget::record(std::uint64_t pixels, double seconds) {
  if (pixels == 0 || !(seconds >= 0.0)) return;
  const double sample = seconds / static_cast<double>(pixels);
  if (!measured()) {
    per_pixel_ = sample;
    return;
  }
  // Follow a rise quickly (a costlier view must not overrun for long), a fall slowly.
  const double rate = sample > per_pixel_ ? 0.5 : 0.2;
  per_pixel_ += rate * (sample - per_pixel_);
}

std::uint64_t FrameBudget::frame_pixels() const {
  if (!measured()) return 0;
  return static_cast<std::uint64_t>(settings_.frame_seconds / per_pixel_);
}

int FrameBudget::next_tile(int tile) const {
  if (!measured()) return settings_.first_tile;
  tile = std::clamp(tile, settings_.min_tile, settings_.max_tile);
  auto cost = [&](int t) { return per_pixel_ * static_cast<double>(t) * static_cast<double>(t); };
  // A tile may cost half the budget: a tile on the busiest part of the image, dearer than
  // the average, then still ends near the budget. Grow only while four tiles of the
  // doubled edge fit, so that between budget / 16 and budget / 2 per tile the edge stays.
  const double budget = settings_.frame_seconds;
  while (tile > settings_.min_tile && cost(tile) > 0.5 * budget) tile = std::max(settings_.min_tile, tile / 2);
  while (tile * 2 <= settings_.max_tile && 4.0 * cost(tile * 2) <= budget) tile *= 2;
  return tile;
}

int FrameBudget::refine_divisor(int d) {
  int best = 1;
  for (int c : kPreviewDivisors) {
    if (2 * c <= d) best = c;
  }
  return best;
}

double FrameBudget::pass_seconds(int width, int height) const {
  return per_pixel_ * static_cast<double>(width) * static_cast<double>(height);
}

int FrameBudget::preview_divisor(int width, int height, int current) const {
  if (!measured()) return std::max(current, 1);
  auto cost = [&](int d) { return pass_seconds((width + d - 1) / d, (height + d - 1) / d); };
  const double budget = settings_.moving_seconds;
  const int coarsest = kPreviewDivisors[std::size(kPreviewDivisors) - 1];
  auto finest_within = [&](double limit) {
    for (int d : kPreviewDivisors) {
      if (cost(d) <= limit) return d;
    }
    return coarsest;
  };
  if (current < 1 || cost(current) > budget) return finest_within(budget);
  return std::min(current, finest_within(0.5 * budget));
}

}  // namespace ot::viewer
