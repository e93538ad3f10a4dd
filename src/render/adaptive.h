// Adaptive sampling's settings and schedule, as Blender Cycles chooses them: a pixel stops
// being traced once its error estimate (adaptive.comp: all samples' mean against the even
// samples' mean) falls below 5 x the noise threshold and no neighbour's is above it. The
// test first runs after min_spp passes, then every `step` passes. Stopping early is a small
// bias: a pixel whose few samples happen to agree stops with them.
#pragma once
#include <string_view>

namespace ot {

// How the passes after the first test reach the active pixels (chosen by measurement:
// docs/bench/log/2026-12-22-adaptive-sampling.md).
enum class AdaptiveDispatch {
  List,  // one lane per active pixel, from adaptive.comp's compacted list
  Mask,  // the tiles as before, lanes of converged pixels idle
};
AdaptiveDispatch parse_adaptive_dispatch(std::string_view name);  // throws ot::Error naming --adaptive-dispatch

struct AdaptiveSampling {
  float threshold = 0.0f;  // the noise threshold; 0: off (every pixel takes every sample)
  int min_spp = 0;         // passes before the first test
  int step = 16;           // passes between tests
  AdaptiveDispatch dispatch = AdaptiveDispatch::List;

  bool on() const { return threshold > 0.0f; }
  // Whether the test runs once `samples` passes are done.
  bool test_after(int samples) const { return on() && samples >= min_spp && (samples - min_spp) % step == 0; }
  // Passes from `samples` to the next test (at least 1): a pass of several samples stops there.
  int samples_to_next_test(int samples) const {
    return samples < min_spp ? min_spp - samples : step - (samples - min_spp) % step;
  }
  // The error a converged pixel stays under (Cycles' factor of 5 on the threshold).
  float error_limit() const { return 5.0f * threshold; }
};

// Cycles' default: max(4, ceil(16 / threshold^0.3)), so 0.1 -> 32, 0.01 -> 64, 0.001 -> 128.
int default_min_spp(float threshold);

// The settings of a render of `spp` samples from a threshold and, if given (> 0), a
// minimum; throws ot::Error naming `where` (a flag or a scene field) for a negative or NaN
// threshold, or a minimum above spp.
AdaptiveSampling adaptive_settings(float threshold, int min_spp, int spp, std::string_view threshold_where,
                                   std::string_view min_where);

}  // namespace ot
