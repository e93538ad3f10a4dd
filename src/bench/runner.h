// One measurement at a time on the GPU: a path-tracing render for a time budget (whole
// passes, then tile by tile once the budget runs out mid-pass), or a fixed set of rays
// cast without shading. Both report what the driver and octrace's buffers hold.
#pragma once
#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "accel/accel.h"
#include "bench/extrapolate.h"
#include "render/raycaster.h"
#include "render/renderer.h"

namespace ot::bench {

struct RenderBudget {
  int spp = 1000;
  double seconds = 0.0;                     // 0: no budget, render every pass
  int tile = 256;                           // largest tile edge (with a budget, chosen from a probe tile)
  const std::atomic<bool>* stop = nullptr;  // polled like the budget: ends the run early
};

struct RenderMeasurement {
  RenderSample sample;
  RenderCounters counters;
  AccelStats accel;
  std::uint64_t gpu_bytes = 0;               // octrace's own buffers, exact
  std::optional<double> gpu_memory_mb;       // driver: free before the renderer minus free after the run
  std::optional<double> gpu_memory_used_mb;  // driver: dedicated minus free after the run (NVX only)
  double setup_seconds = 0.0;                // accelerator build, upload, kernel compilation
  std::uint64_t triangles = 0, spheres = 0;
  int tile = 0;  // the tile edge used
};

// Called after each pass, and after each tile when passes are slow.
using SampleFn = std::function<void(const RenderSample&)>;

// Renders `scene` (image size, depth and seed as set in scene.render) with one
// accelerator. Throws ot::Error where octrace refuses (a driver that cut loops short,
// buffers over the driver's limit).
RenderMeasurement measure_render(const gpu::GlInfo& gl, Scene& scene, AccelKind accel, const AccelParams& params,
                                 const RenderBudget& budget, const SampleFn& on_sample);

struct RaycastMeasurement {
  std::size_t count = 0;  // rays cast
  double seconds = 0.0;   // per repetition
  std::uint64_t rays_hit = 0;
  std::vector<std::uint32_t> prims;  // primitive hit per ray (OT_NO_PRIM: none)
  double rays_per_second() const { return seconds > 0.0 ? static_cast<double>(count) / seconds : 0.0; }
};

RaycastMeasurement measure_raycast(const gpu::GlInfo& gl, const GpuScene& scene, const Accel& accel,
                                   const std::vector<gpu::RayQuery>& rays, int repeats);

// Every `stride`-th ray, so that brute force stays within about `tests` ray-primitive
// tests; stride 1 when the whole set fits.
std::size_t subset_stride(std::size_t rays, std::size_t prims, double tests);
std::vector<gpu::RayQuery> take_every(const std::vector<gpu::RayQuery>& rays, std::size_t stride);

// The fraction of rays whose hit primitive is the same in both (both missing counts).
double agreement(const std::vector<std::uint32_t>& a, const std::vector<std::uint32_t>& b);

}  // namespace ot::bench
