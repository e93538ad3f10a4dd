// Adaptive sampling's settings (render/adaptive.h).
#include "render/adaptive.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace ot {

AdaptiveDispatch parse_adaptive_dispatch(std::string_view name) {
  if (name == "list") return AdaptiveDispatch::List;
  if (name == "mask") return AdaptiveDispatch::Mask;
  throw Error("--adaptive-dispatch", fmt::format("unknown dispatch \"{}\" (expected list or mask)", name));
}

int default_min_spp(float threshold) {
  if (!(threshold > 0.0f)) return 0;
  const double n = std::ceil(16.0 / std::pow(static_cast<double>(threshold), 0.3));
  return static_cast<int>(std::clamp(n, 4.0, static_cast<double>(1 << 24)));
}

AdaptiveSampling adaptive_settings(float threshold, int min_spp, int spp, std::string_view threshold_where,
                                   std::string_view min_where) {
  if (!std::isfinite(threshold) || threshold < 0.0f) {
    throw Error(std::string(threshold_where),
                fmt::format("noise threshold {} is not a number of 0 (off) or more", threshold));
  }
  if (min_spp < 0) throw Error(std::string(min_where), fmt::format("minimum spp {} is negative", min_spp));
  AdaptiveSampling a;
  a.threshold = threshold;
  if (!a.on()) return a;
  if (min_spp > spp) {
    throw Error(std::string(min_where),
                fmt::format("minimum of {} spp is more than the render's {} spp", min_spp, spp));
  }
  // The default never asks for more than the render has; a pixel then takes every sample.
  a.min_spp = min_spp > 0 ? min_spp : std::min(default_min_spp(threshold), spp);
  return a;
}

}  // namespace ot
