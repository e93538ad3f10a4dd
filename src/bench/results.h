// Every figure a benchmark produces, as plain records the report writers turn into
// Markdown, CSV and JSON. A figure that could not be measured is NaN (written as null or
// "–") and its record says why in `note`.
#pragma once
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "bench/machine.h"

namespace ot::bench {

inline constexpr double kNone = std::numeric_limits<double>::quiet_NaN();
inline bool has(double v) { return !std::isnan(v); }

// One row of Table 6.2: a scene rendered with one accelerator.
struct RunRecord {
  std::string scene, label, scene_file, accel;
  double triangles = kNone, model_triangles = kNone, spheres = kNone;
  int width = 0, height = 0, spp = 0, max_depth = 0, tile = 0;
  std::string status;  // "measured", "estimated" or "failed"
  std::string note;    // how the figure was obtained, or why it is missing
  // What was measured.
  double passes_done = kNone;  // passes, fractional where the budget ended one midway
  double measured_seconds = kNone;
  double rays = kNone, rays_hit = kNone;
  double rays_per_second = kNone;  // rays that hit (camera, bounce, shadow) per second
  double rays_hit_per_pass = kNone;
  int rounds = 0;                          // rounds that measured this run; the fastest is kept
  double slowest_rays_per_second = kNone;  // of those rounds, where there were several
  // Totals for `spp` passes: measured, or extrapolated.
  std::string estimate_basis;  // "measured", "rays" or "work" (see extrapolate.h)
  double total_seconds = kNone, ms_per_frame = kNone;
  double estimate_by_work_seconds = kNone, estimate_by_rays_seconds = kNone;
  double speedup = kNone;  // rays per second over the scene's run without accelerator
  // Memory and the accelerator.
  double gpu_bytes = kNone;           // octrace's own buffers
  double gpu_memory_mb = kNone;       // driver: free before minus free after
  double gpu_memory_used_mb = kNone;  // driver: whole device (NVX only)
  double nodes = kNone, leaves = kNone, height_levels = kNone, accel_bytes = kNone, build_seconds = kNone;
  double setup_seconds = kNone, load_seconds = kNone;
};

// One point of the scaling series: a model size with one accelerator.
struct ScalingRecord {
  std::string mesh, model_file, accel;
  double triangles = kNone;  // the model's (the box adds its own; see scene_triangles)
  double scene_triangles = kNone;
  std::string status, note;
  double load_seconds = kNone, build_seconds = kNone;
  double nodes = kNone, height_levels = kNone, accel_bytes = kNone, bytes_per_triangle = kNone;
  double gpu_bytes = kNone, gpu_bytes_per_triangle = kNone;  // the scene's GPU buffers, accelerator included
  double passes_done = kNone, render_seconds = kNone, rays_per_second = kNone;
  double primary_rays_per_second = kNone, diffuse_rays_per_second = kNone;
};

// Rays cast without shading: one ray set, one tracer (none, octree, bvh on the GPU, or
// embree on the CPU).
struct RaycastRecord {
  std::string series;  // "table" (the thesis's scenes) or "scaling"
  std::string scene, rays, tracer;
  double triangles = kNone;
  std::string status, note;
  double count = kNone, stride = kNone;  // rays cast; every stride-th of the set (brute force)
  double seconds = kNone, rays_per_second = kNone, rays_hit = kNone;
  double build_seconds = kNone, bytes = kNone;
  double agreement = kNone;    // fraction of rays hitting the same primitive as the octree
  double over_embree = kNone;  // rays per second over Embree's on the same rays
  // Work per ray counted by the C++ mirror (the -cpu rows; accel/ray_work.h), and the share
  // of lane slots busy in groups of 8 consecutive rays run in lock step.
  double work_rays = kNone, steps_per_ray = kNone, tests_per_ray = kNone;
  double busy_steps = kNone, busy_tests = kNone;
};

struct BenchSettings {
  bool quick = false;
  int width = 0, height = 0, spp = 0, max_depth = 0;
  double budget_seconds = 0.0, scaling_budget_seconds = 0.0;
  std::size_t diffuse_rays = 0;
  int repeats = 1;
  double brute_tests = 0.0;
  int rounds = 1;  // measurements of each run of the table (or point of the sweep); the best is kept
  std::string octree_params, bvh_params;
  std::string command;
};

struct BenchResults {
  MachineInfo machine;
  BenchSettings settings;
  std::string octrace_version;
  std::string embree;  // Embree's version, or why it is absent
  int embree_threads = 0;
  std::vector<RunRecord> runs;
  std::vector<ScalingRecord> scaling;
  std::vector<RaycastRecord> raycast;
  double wall_seconds = 0.0;
};

// The octree parameter sweep: one leaf limit and depth limit on one scene.
struct SweepRecord {
  std::string scene;
  int leaf_size = 0, max_depth = 0;
  double triangles = kNone;
  std::string status, note;
  double nodes = kNone, leaves = kNone, height_levels = kNone, references = kNone, max_leaf = kNone;
  double accel_bytes = kNone, build_seconds = kNone;
  double passes_done = kNone, render_seconds = kNone, rays_per_second = kNone;
  double primary_rays_per_second = kNone, diffuse_rays_per_second = kNone;
  int rounds = 0;  // measurements of this point; the best of them is kept
};

struct SweepResults {
  MachineInfo machine;
  BenchSettings settings;
  std::string octrace_version;
  std::vector<int> leaf_sizes, max_depths;
  std::vector<SweepRecord> points;
  double wall_seconds = 0.0;
};

}  // namespace ot::bench
