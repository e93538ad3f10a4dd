#include "bench/extrapolate.h"

#include <fmt/format.h>

#include "core/error.h"

namespace ot::bench {

double passes_done(const RenderSample& s) {
  return s.passes + (s.tiles_per_pass > 0 ? static_cast<double>(s.tiles) / s.tiles_per_pass : 0.0);
}

bool is_complete(const RenderSample& s) { return s.passes >= s.spp_target; }

double rays_per_second(const RenderSample& s) {
  return s.seconds > 0.0 ? static_cast<double>(s.rays_hit) / s.seconds : 0.0;
}

std::optional<double> rays_hit_per_pass(const RenderSample& s) {
  if (s.passes <= 0) return std::nullopt;
  return static_cast<double>(s.rays_hit_full_passes) / s.passes;
}

const char* basis_name(EstimateBasis b) {
  switch (b) {
    case EstimateBasis::Measured:
      return "measured";
    case EstimateBasis::Rays:
      return "rays";
    case EstimateBasis::Work:
      return "work";
  }
  return "?";
}

Extrapolation extrapolate(const RenderSample& s, std::optional<double> reference_rays_per_pass) {
  const double done = passes_done(s);
  if (!(done > 0.0) || !(s.seconds > 0.0) || s.spp_target <= 0) {
    throw Error("a benchmark run rendered nothing, so nothing can be extrapolated from it");
  }
  Extrapolation e;
  e.by_work_seconds = s.seconds / done * s.spp_target;
  const double rate = rays_per_second(s);
  if (reference_rays_per_pass && *reference_rays_per_pass > 0.0 && rate > 0.0) {
    e.by_rays_seconds = *reference_rays_per_pass * s.spp_target / rate;
  }
  if (is_complete(s)) {
    e.basis = EstimateBasis::Measured;
    e.total_seconds = s.seconds;
  } else if (e.by_rays_seconds) {
    e.basis = EstimateBasis::Rays;
    e.total_seconds = *e.by_rays_seconds;
  } else {
    e.basis = EstimateBasis::Work;
    e.total_seconds = e.by_work_seconds;
  }
  e.ms_per_frame = e.total_seconds / s.spp_target * 1000.0;
  return e;
}

std::string describe(const RenderSample& s, const Extrapolation& e, const std::string& reference_accel) {
  std::string done = s.passes > 0 ? fmt::format("{} of {} spp", s.passes, s.spp_target) : "";
  if (s.tiles > 0) {
    done += fmt::format("{}{} of {} tiles of {}", done.empty() ? "" : " and ", s.tiles, s.tiles_per_pass,
                        s.passes > 0 ? "the next pass" : "the first pass");
  }
  switch (e.basis) {
    case EstimateBasis::Measured:
      return fmt::format("measured: {} spp in {:.1f} s", s.passes, s.seconds);
    case EstimateBasis::Rays:
      return fmt::format(
          "estimate: {} rendered in {:.1f} s at {:.4g} rays/s; total = rays of {} spp (per-pass count from the {} "
          "run, same paths) / those rays/s; scaling the time of the work done instead gives {:.4g} s",
          done, s.seconds, rays_per_second(s), s.spp_target, reference_accel, e.by_work_seconds);
    case EstimateBasis::Work:
      return fmt::format("estimate: {} rendered in {:.1f} s; total = that time scaled to {} spp", done, s.seconds,
                         s.spp_target);
  }
  return "";
}

}  // namespace ot::bench
