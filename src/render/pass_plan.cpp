#include "render/pass_plan.h"

#include <algorithm>
#include <cmath>

namespace ot {

PassPlan next_pass(const PassPlan& last, double pixels, double seconds, int most_tile) {
  const int twice = std::min(2 * last.samples, kMostPassSamples);
  if (!(seconds > 0.0) || !(pixels > 0.0)) return {twice, last.tile, last.batch};
  const double per_sample = seconds / (pixels * last.samples);  // one pixel's sample
  PassPlan next;
  next.samples = std::clamp(static_cast<int>(kPassSeconds / (per_sample * pixels)), 1, twice);
  const double edge = std::sqrt(kTileSeconds / (per_sample * next.samples));
  next.tile = std::clamp(static_cast<int>(edge / 8.0) * 8, std::min(kLeastTile, most_tile), most_tile);
  const double tile_seconds = per_sample * next.samples * next.tile * next.tile;
  next.batch = static_cast<int>(std::clamp(kTileSeconds / tile_seconds, 1.0, 65536.0));
  return next;
}

}  // namespace ot
