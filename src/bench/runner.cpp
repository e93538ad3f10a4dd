// One measurement at a time on the GPU (bench/runner.h). measure_render runs in phases:
// set the renderer up (record_setup), probe a tile to choose the tile edge (probe_tile),
// render passes against the budget (render_passes: trace_pass, finish_pass), and count
// what was done (record_totals).
#include "bench/runner.h"

#include <epoxy/gl.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "bench/machine.h"
#include "core/clock.h"
#include "core/error.h"

namespace ot::bench {
namespace {

std::optional<double> used_gpu_memory_mb(const gpu::GlInfo& gl) {
  if (!gl.nvx_memory_info) return std::nullopt;
  GLint dedicated = 0;
  glGetIntegerv(0x9047 /* GPU_MEMORY_INFO_DEDICATED_VIDMEM_NVX */, &dedicated);
  std::optional<double> free = free_gpu_memory_mb(gl);
  if (!free) return std::nullopt;
  return static_cast<double>(dedicated) * 1024.0 / 1e6 - *free;
}

RendererOptions renderer_options(AccelKind accel, const AccelParams& params, const RenderBudget& budget) {
  RendererOptions options;
  options.accel = accel;
  options.accel_params = params;
  options.tile = budget.tile;
  return options;
}

// What the set-up built: its time (accelerator build, upload, kernel compilation) and size.
void record_setup(const Renderer& renderer, double seconds, RenderMeasurement& m) {
  m.setup_seconds = seconds;
  m.accel = renderer.accel_stats();
  m.triangles = renderer.gpu_scene().triangles.size();
  m.spheres = renderer.gpu_scene().spheres.size();
}

// The probe tile's counts (left out of the run's) and its time scaled to a pass, and the
// tile edge chosen from it.
struct Probe {
  std::uint64_t rays = 0, hits = 0;
  double pass_seconds = 0.0;
  int tile = 0;
};

// With a budget, one probe tile of 16x16 pixels (rendered, then forgotten) gives the
// time per pixel, and the tile edge is chosen so that a tile takes about a hundredth of
// the budget: the budget is checked after each tile, and a GPU still gets tiles big
// enough to fill it.
Probe probe_tile(Renderer& renderer, const RenderBudget& budget) {
  Probe p;
  p.tile = budget.tile;
  if (!(budget.seconds > 0.0)) return p;  // no budget: no probe, the largest tile
  renderer.set_tile(16);
  const auto probe = Clock::now();
  renderer.render_tiles(1);
  glFinish();
  const double t = std::max(1e-6, seconds_since(probe));
  RenderCounters c = renderer.counters();
  p.rays = c.rays;
  p.hits = c.rays_hit;
  renderer.reset();
  p.pass_seconds = t * renderer.tiles_per_pass();
  const double target = std::clamp(budget.seconds / 100.0, 0.02, 2.0);
  const int edge = static_cast<int>(16.0 * std::sqrt(target / t));
  p.tile = std::clamp(edge / 16 * 16, 16, std::max(16, budget.tile));
  renderer.set_tile(p.tile);
  return p;
}

// The passes of one run, timed from their start, and the sample they report.
struct PassRun {
  Renderer& renderer;
  const RenderBudget& budget;
  const SampleFn& on_sample;
  RenderSample& s;
  std::uint64_t base_hits;
  Clock::time_point start = Clock::now();

  bool over_budget() const {
    return (budget.seconds > 0.0 && seconds_since(start) >= budget.seconds) || (budget.stop && budget.stop->load());
  }
  std::uint64_t hits() const { return renderer.counters().rays_hit - base_hits; }
  void report() const {
    if (on_sample) on_sample(s);
  }
};

// The tiles of one pass, one at a time; in a slow pass each is waited for and reported.
// Returns whether the pass finished (false: the budget ran out within it).
bool trace_pass(PassRun& run, bool slow) {
  RenderSample& s = run.s;
  s.tiles = 0;
  while (!run.renderer.render_tiles(1)) {
    ++s.tiles;
    if (!slow) continue;
    glFinish();
    s.seconds = seconds_since(run.start);
    s.rays_hit = run.hits();
    run.report();
    if (run.over_budget()) return false;
  }
  return true;
}

// A finished pass's counts; returns whether the next pass counts as slow (over a second).
bool finish_pass(PassRun& run, Clock::time_point pass_start) {
  RenderSample& s = run.s;
  s.tiles = 0;
  s.passes = run.renderer.samples();
  s.rays_hit = s.rays_hit_full_passes = run.hits();
  return run.budget.seconds > 0.0 && seconds_since(pass_start) > 1.0;
}

// Passes until the samples are done or the budget runs out. While passes are quick, the
// clock is read once per pass (reading the counters waits for the GPU); when a pass takes
// over a second, after each tile too, with glFinish, so that a slow pass (brute force)
// cannot overrun the budget by more than a tile.
void render_passes(Renderer& renderer, const RenderBudget& budget, const Probe& probe, const SampleFn& on_sample,
                   RenderSample& s) {
  s.spp_target = budget.spp;
  s.tiles_per_pass = renderer.tiles_per_pass();
  PassRun run{renderer, budget, on_sample, s, probe.hits};
  bool slow = budget.seconds > 0.0 && probe.pass_seconds > 1.0;
  bool stopped = false;
  while (renderer.samples() < budget.spp && !stopped) {
    const auto pass_start = Clock::now();
    const bool finished = trace_pass(run, slow);
    stopped = !finished;
    if (finished) slow = finish_pass(run, pass_start);
    s.seconds = seconds_since(run.start);
    run.report();
    if (run.over_budget()) stopped = true;
  }
  glFinish();
  s.seconds = seconds_since(run.start);
}

// The run's counts without the probe's, octrace's buffers, and the driver's memory figures.
void record_totals(const gpu::GlInfo& gl, Renderer& renderer, const Probe& probe,
                   const std::optional<double>& free_before, RenderMeasurement& m) {
  m.counters = renderer.counters();
  m.counters.rays -= probe.rays;
  m.counters.rays_hit -= probe.hits;
  m.sample.rays_hit = m.counters.rays_hit;
  m.gpu_bytes = renderer.gpu_bytes();
  if (std::optional<double> free_after = free_gpu_memory_mb(gl); free_before && free_after) {
    m.gpu_memory_mb = *free_before - *free_after;
  }
  m.gpu_memory_used_mb = used_gpu_memory_mb(gl);
}

}  // namespace

RenderMeasurement measure_render(const gpu::GlInfo& gl, Scene& scene, AccelKind accel, const AccelParams& params,
                                 const RenderBudget& budget, const SampleFn& on_sample) {
  RenderMeasurement m;
  glFinish();
  const std::optional<double> free_before = free_gpu_memory_mb(gl);
  const auto setup_start = Clock::now();
  Renderer renderer(gl, scene, renderer_options(accel, params, budget));
  renderer.prepare();
  glFinish();
  record_setup(renderer, seconds_since(setup_start), m);
  const Probe probe = probe_tile(renderer, budget);
  m.tile = probe.tile;
  render_passes(renderer, budget, probe, on_sample, m.sample);
  record_totals(gl, renderer, probe, free_before, m);
  return m;
}

RaycastMeasurement measure_raycast(const gpu::GlInfo& gl, const GpuScene& scene, const Accel& accel,
                                   const std::vector<gpu::RayQuery>& rays, int repeats) {
  RayCaster caster(gl, scene, accel);
  RaycastResult r = caster.cast(rays, false, repeats);
  RaycastMeasurement m;
  m.count = rays.size();
  m.seconds = r.seconds;
  m.rays_hit = r.rays_hit;
  m.prims.reserve(r.hits.size());
  for (const gpu::HitRecord& h : r.hits) m.prims.push_back(h.prim);
  return m;
}

std::size_t subset_stride(std::size_t rays, std::size_t prims, double tests) {
  if (rays == 0 || prims == 0) return 1;
  double fit = tests / static_cast<double>(prims);  // rays that fit
  if (fit >= static_cast<double>(rays)) return 1;
  return static_cast<std::size_t>(std::ceil(static_cast<double>(rays) / std::max(1.0, fit)));
}

std::vector<gpu::RayQuery> take_every(const std::vector<gpu::RayQuery>& rays, std::size_t stride) {
  stride = std::max<std::size_t>(1, stride);
  std::vector<gpu::RayQuery> out;
  out.reserve(rays.size() / stride + 1);
  for (std::size_t i = 0; i < rays.size(); i += stride) out.push_back(rays[i]);
  return out;
}

double agreement(const std::vector<std::uint32_t>& a, const std::vector<std::uint32_t>& b) {
  if (a.size() != b.size()) throw Error("cannot compare hits of ray sets of different sizes");
  if (a.empty()) return 1.0;
  std::size_t same = 0;
  for (std::size_t i = 0; i < a.size(); ++i) same += a[i] == b[i];
  return static_cast<double>(same) / static_cast<double>(a.size());
}

}  // namespace ot::bench
