// A whole headless render, as `octrace render` runs it: load the scene, build the
// accelerator, trace the passes (resuming from a checkpoint if asked), report progress,
// stop cleanly on request, and write the image, the checkpoint and the statistics.
#pragma once
#include <array>
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "accel/accel.h"
#include "image/image.h"
#include "render/renderer.h"

namespace ot {

// The first hit's arbitrary output variables (--aov; Renderer::render_aovs): layers of an
// EXR output, or PFM files beside a PNG or PFM one (out.png -> out.albedo.pfm).
enum class Aov { Albedo, Normal, Depth };
inline constexpr std::array<std::string_view, 3> kAovNames = {"albedo", "normal", "depth"};
Aov parse_aov(std::string_view name);   // throws ot::Error naming --aov
inline constexpr int kAovSamples = 16;  // camera rays per pixel behind each AOV value
std::filesystem::path aov_file(const std::filesystem::path& out, Aov aov);

struct RenderJob {
  std::filesystem::path scene;
  std::filesystem::path out = "out.png";
  std::optional<int> spp, width, height, max_depth;
  std::optional<std::uint32_t> seed;
  AccelKind accel = AccelKind::Octree;
  AccelParams accel_params;
  SamplerKind sampler = SamplerKind::Sobol;
  std::uint32_t first_sample = 0;  // the first sample index of each pixel's sequence (a shard's start)
  // Adaptive sampling (render/adaptive.h); unset: the scene's, else off and derived.
  std::optional<float> noise_threshold;
  std::optional<int> min_spp;
  AdaptiveDispatch adaptive_dispatch = AdaptiveDispatch::List;
  int tile = 256;
  ToneMap tonemap = ToneMap::Clamp;
  float exposure = 0.0f;
  std::filesystem::path stats;       // empty: none
  std::filesystem::path checkpoint;  // empty: out + ".ckpt"
  std::filesystem::path resume;      // empty: start afresh
  std::vector<Aov> aovs;
  bool debug_gl = false;
};

struct RenderReport {
  double seconds = 0.0;        // rendering wall time (this run plus a resumed checkpoint's)
  double setup_seconds = 0.0;  // loading, building, uploading, compiling
  int spp = 0;                 // passes done (with adaptive sampling, the most samples any pixel took)
  std::uint32_t first_sample = 0;
  float noise_threshold = 0.0f;        // 0: adaptive sampling off
  int min_spp = 0;                     // passes before its first test
  std::uint64_t samples_total = 0;     // samples traced, over all pixels (dropped NaN ones included)
  std::uint64_t pixels_converged = 0;  // pixels the last test stopped
  SamplerKind sampler = SamplerKind::Sobol;
  int width = 0, height = 0;
  RenderCounters counters;
  AccelStats accel;
  std::uint64_t gpu_bytes = 0;
  std::string renderer;
  std::uint64_t triangles = 0, spheres = 0;
  bool interrupted = false;
  bool wrote_outputs = true;  // false: stopped before a fresh render's first sample, nothing written
  double rays_per_second() const { return seconds > 0.0 ? static_cast<double>(counters.rays_hit) / seconds : 0.0; }
};

// Called after each batch of tiles (render/pass_plan.h): samples per pixel done (with the
// share of the pass in flight), samples wanted, seconds so far, rays hit so far.
using ProgressFn = std::function<void(double done, int total, double seconds, std::uint64_t rays_hit)>;

// Throws ot::Error on bad input. `stop` is polled between batches; a pass it stops midway is
// taken back, so the image written is that of the passes finished.
RenderReport run_render_job(const RenderJob& job, const std::atomic<bool>& stop, const ProgressFn& progress);

void write_stats_json(const std::filesystem::path& file, const RenderReport& report);

}  // namespace ot
