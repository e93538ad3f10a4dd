// The viewer's tile batches within a frame (viewer/tile_plan.h).
#include "viewer/tile_plan.h"

#include <algorithm>

namespace ot::viewer {

int next_tile_batch(const FrameTiles& frame, int tile, int left, double elapsed) {
  if (frame.allowed == 0) return 1;
  const std::uint64_t allowed = frame.allowed, pixels = frame.pixels;
  const std::uint64_t tile_px = static_cast<std::uint64_t>(tile) * static_cast<std::uint64_t>(tile);
  // Stop at the budget; on drivers that trace at dispatch (llvmpipe) the clock also stops
  // a frame whose tiles turn out costlier than estimated.
  if (frame.tiles > 0 && (pixels + tile_px > allowed || elapsed >= frame.limit_seconds)) return 0;
  const std::uint64_t fit = std::max<std::uint64_t>(1, (allowed - std::min(allowed, pixels)) / tile_px);
  const std::uint64_t chunk = std::max<std::uint64_t>(1, allowed / tile_px / 4);
  return static_cast<int>(std::min<std::uint64_t>({fit, chunk, static_cast<std::uint64_t>(left)}));
}

}  // namespace ot::viewer
