// How a render splits into passes, tiles and batches of tiles, from the speed measured so
// far. A pass holds as many samples per pixel as take about kPassSeconds (at most twice the
// last pass's, at most kMostPassSamples): the more samples an invocation traces, the busier
// its SIMD lanes stay (path regeneration, Renderer::set_pass_samples). Tiles shrink from the
// job's edge (at most to kLeastTile) until one takes about kTileSeconds, and tiles that take
// less go in batches of about that long; between batches the render waits for the GPU,
// reports progress and hears a stop. The image does not depend on the split.
#pragma once

namespace ot {

constexpr double kPassSeconds = 5.0;
constexpr double kTileSeconds = 0.5;
constexpr int kMostPassSamples = 64;
constexpr int kLeastTile = 32;

struct PassPlan {
  int samples = 1;  // per pixel
  int tile = 256;   // tile edge
  int batch = 1;    // tiles dispatched between two waits for the GPU
};

// The plan after a pass `last` traced its samples of `pixels` pixels in `seconds`, tiles
// at most `most_tile` pixels wide. Without a time (or pixels) the samples double.
PassPlan next_pass(const PassPlan& last, double pixels, double seconds, int most_tile);

}  // namespace ot
