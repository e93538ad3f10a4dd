// Which tiles the viewer traces in a frame: after each batch, how many more tiles of the
// pass fit the frame's budget of pixel samples and time. The frame budget
// (viewer/frame_budget.h) says how many pixels a frame may trace; this spends them in
// batches of a quarter of them, so that a frame whose tiles turn out costlier than
// estimated can still stop in time. Pure arithmetic, so the tests can drive it.
#pragma once
#include <cstdint>

namespace ot::viewer {

// A frame's tracing so far, and what it may trace.
struct FrameTiles {
  std::uint64_t allowed = 0;   // pixel samples the frame may trace; 0 until measured
  double limit_seconds = 0.0;  // its tracing time
  std::uint64_t pixels = 0;    // pixel samples traced so far
  int tiles = 0;               // tiles traced so far
};

// The tiles to trace next, with square tiles of edge `tile` and `left` tiles left in the
// pass, `elapsed` seconds into the frame's tracing: 0 once the next tile would pass the
// pixels allowed or the time is up (never for the frame's first batch). With nothing
// measured yet (allowed 0) one tile.
int next_tile_batch(const FrameTiles& frame, int tile, int left, double elapsed);

}  // namespace ot::viewer
