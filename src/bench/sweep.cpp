// The octree parameter sweep: for each scene and each (leaf limit, depth limit) of a grid,
// the tree's size and build time, path-tracing rays per second for a time budget, and ray
// casting of the camera rays and of diffuse rays — the measurements behind the defaults
// in accel/accel.h.
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <functional>
#include <optional>

#include "accel/ray_sets.h"
#include "bench/bench.h"
#include "bench/report.h"
#include "bench/runner.h"
#include "bench/scenes.h"
#include "core/clock.h"
#include "core/error.h"
#include "gpu/context.h"

namespace ot::bench {
namespace {

double num(std::uint64_t v) { return static_cast<double>(v); }

void check_grid(const SweepOptions& o) {
  for (int leaf : o.leaf_sizes) {
    if (leaf < 1) throw Error("--leaf-sizes", fmt::format("a leaf limit must be at least 1, not {}", leaf));
  }
  for (int depth : o.max_depths) {
    if (depth < 0 || depth > kOctreeMaxDepth)
      throw Error("--depths", fmt::format("a depth limit must be 0 to {}, not {}", kOctreeMaxDepth, depth));
  }
}

// A scene of the sweep, loaded once for every point, with its two ray sets.
struct SweepScene {
  const BenchScene* scene;
  std::optional<Scene> s;
  std::optional<GpuScene> gpu;
  std::vector<gpu::RayQuery> primary, diffuse;
  std::string error;
};

SweepScene load_sweep_scene(const BenchScene& bs, const SweepOptions& o) {
  SweepScene l{&bs, std::nullopt, std::nullopt, {}, {}, {}};
  try {
    l.s = load_scene(bs.file);
    l.s->render.width = o.width;
    l.s->render.height = o.height;
    l.s->render.spp = o.spp;
    l.gpu = build_gpu_scene(*l.s);
    l.primary = make_primary_rays(*l.s, *l.gpu, o.width, o.height, 1);
    l.diffuse = make_diffuse_rays(*l.gpu, o.diffuse_rays, 1);
  } catch (const Error& e) {
    l.error = e.what();
    l.s.reset();
  }
  return l;
}

// One point of the grid, once: path tracing for the budget, then ray casting both sets.
void measure_point(const gpu::GlInfo& gl, SweepScene& l, const SweepOptions& o, const std::atomic<bool>& stop,
                   BenchProgress& p, const std::function<void()>& report, SweepRecord& r) {
  if (!l.s) throw Error(l.error);
  AccelParams params;
  params.octree.leaf_size = r.leaf_size;
  params.octree.max_depth = r.max_depth;
  RenderBudget budget{o.spp, o.budget_seconds, 256, &stop};
  RenderMeasurement m = measure_render(gl, *l.s, AccelKind::Octree, params, budget, [&](const RenderSample& s) {
    p.fraction = 0.7 * std::min(1.0, std::max(passes_done(s) / s.spp_target, s.seconds / o.budget_seconds));
    p.rays_per_second = rays_per_second(s);
    p.detail = fmt::format("{:.4g} spp", passes_done(s));
    report();
  });
  r.triangles = num(m.triangles);
  r.nodes = num(m.accel.nodes);
  r.leaves = num(m.accel.leaves);
  r.height_levels = m.accel.height;
  r.references = num(m.accel.references);
  r.max_leaf = num(m.accel.max_leaf);
  r.accel_bytes = num(m.accel.bytes);
  r.passes_done = passes_done(m.sample);
  r.render_seconds = m.sample.seconds;
  r.rays_per_second = rays_per_second(m.sample);
  Accel accel = build_accel(AccelKind::Octree, *l.gpu, params);
  r.build_seconds = std::min(m.accel.build_seconds, accel.stats.build_seconds);
  r.primary_rays_per_second = measure_raycast(gl, *l.gpu, accel, l.primary, o.repeats).rays_per_second();
  p.fraction = 0.85;
  report();
  r.diffuse_rays_per_second = measure_raycast(gl, *l.gpu, accel, l.diffuse, o.repeats).rays_per_second();
  r.status = "measured";
  r.rounds = 1;
  r.note = fmt::format("{:.4g} spp in {:.1f} s", r.passes_done, r.render_seconds);
}

// A point keeps its best figures over the rounds (other work on the machine only ever
// slows a run down).
void keep_best(SweepRecord& best, const SweepRecord& r) {
  if (best.status != "measured") {
    best = r;
    return;
  }
  if (r.status != "measured") return;
  if (r.rays_per_second > best.rays_per_second) {
    best.rays_per_second = r.rays_per_second;
    best.passes_done = r.passes_done;
    best.render_seconds = r.render_seconds;
    best.note = r.note;
  }
  best.build_seconds = std::min(best.build_seconds, r.build_seconds);
  best.primary_rays_per_second = std::max(best.primary_rays_per_second, r.primary_rays_per_second);
  best.diffuse_rays_per_second = std::max(best.diffuse_rays_per_second, r.diffuse_rays_per_second);
  ++best.rounds;
}

}  // namespace

void apply_quick(SweepOptions& o) {
  o.quick = true;
  o.leaf_sizes = {8, 16};
  o.max_depths = {8, 12};
  o.width = o.height = 64;
  o.spp = 8;
  o.budget_seconds = 1.0;
  o.diffuse_rays = 1 << 12;
  o.repeats = 1;
  o.rounds = 1;
}

SweepResults run_sweep(const SweepOptions& o, const std::atomic<bool>& stop, const BenchProgressFn& progress) {
  const auto start = Clock::now();
  const std::filesystem::path scene_dir = find_scene_dir(o.scene_dir);
  prepare_out_dir(o.out);
  std::vector<BenchScene> scenes;
  for (const std::string& s : o.scenes) scenes.push_back(resolve_scene(s, scene_dir));
  check_grid(o);

  gpu::HeadlessContext context;
  const gpu::GlInfo& gl = context.info();
  SweepResults results;
  results.machine = query_machine(context);
  results.octrace_version = o.version;
  results.leaf_sizes = o.leaf_sizes;
  results.max_depths = o.max_depths;
  results.settings = settings_of(o);

  BenchProgress p;
  p.steps = static_cast<int>(scenes.size() * o.leaf_sizes.size() * o.max_depths.size()) * o.rounds;
  if (o.rounds < 1) throw Error("--rounds", "the sweep needs at least one round");
  const std::function<void()> report = [&] {
    if (progress) progress(p);
  };
  auto save = [&] {
    results.machine.finished = local_time_iso();
    results.machine.load_end = load_average();
    results.wall_seconds = seconds_since(start);
    write_sweep_reports(o.out, results);
  };
  std::vector<SweepScene> loaded;
  for (const BenchScene& bs : scenes) loaded.push_back(load_sweep_scene(bs, o));

  // Every point is measured once per round, the grid in the same order each round.
  for (int round = 0; round < o.rounds && !stop.load(); ++round) {
    std::size_t k = 0;
    for (SweepScene& l : loaded) {
      for (int leaf : o.leaf_sizes) {
        for (int depth : o.max_depths) {
          if (stop.load()) break;
          SweepRecord r;
          r.scene = l.scene->name;
          r.leaf_size = leaf;
          r.max_depth = depth;
          p.what = fmt::format("{} leaf {} depth {}{}", r.scene, leaf, depth,
                               o.rounds > 1 ? fmt::format(" (round {} of {})", round + 1, o.rounds) : "");
          p.fraction = 0.0;
          p.detail.clear();
          report();
          try {
            measure_point(gl, l, o, stop, p, report, r);
          } catch (const Error& e) {
            r.status = "failed";
            r.note = e.what();
          }
          if (k == results.points.size())
            results.points.push_back(r);
          else
            keep_best(results.points[k], r);
          ++k;
          p.fraction = 1.0;
          report();
          ++p.step;
          save();
        }
      }
    }
  }
  save();
  return results;
}

}  // namespace ot::bench
