// octrace bench: the thesis's Table 6.2 (its four scenes with no accelerator, the octree
// and the BVH), ray casting alone with Embree beside it, and the scaling series. Every
// run is measured on one OpenGL context, one after another; reports are rewritten after
// each step, so an interrupted benchmark leaves what it measured.
#pragma once
#include <atomic>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "accel/accel.h"
#include "bench/results.h"

namespace ot::bench {

// What the bench and the octree sweep both take (the sweep's defaults: SweepOptions).
struct RunOptions {
  bool quick = false;
  int width = 600, height = 600;
  int spp = 1000;
  double budget_seconds = 120.0;  // per run of the table (per point of the sweep); 0: every pass
  std::size_t diffuse_rays = 1 << 20;
  int repeats = 3;
  int rounds = 1;  // the table (the grid) is measured this many times; each run keeps its fastest
  std::filesystem::path out = "bench-results";
  std::filesystem::path scene_dir;  // empty: found (see scenes.h)
  bool plots = true;
  std::string command;  // the command line, for the report
  std::string version;  // octrace's
};

// The settings a report prints, from what both take.
BenchSettings settings_of(const RunOptions& o);

struct BenchOptions : RunOptions {
  int max_depth = -1;               // -1: the scene's
  std::vector<std::string> scenes;  // names or scene files; empty: the thesis's four
  std::vector<AccelKind> accels{AccelKind::None, AccelKind::Octree, AccelKind::Bvh};
  double scaling_budget_seconds = 30.0;
  bool scaling = true, raycast = true, embree = true;
  bool cpu_raycast = true;   // ray casting also on one CPU thread, by the traversal's C++ mirror
  double brute_tests = 5e8;  // brute-force ray casting: about this many ray-primitive tests
  AccelParams params;
};

// The settings --quick stands for (small image, few samples, short budgets).
void apply_quick(BenchOptions& o);

struct BenchProgress {
  int step = 0, steps = 0;  // this step (from 0) of all
  std::string what;         // "dragon none", "raycast hubble", "scaling dragon-871k bvh"
  double fraction = 0.0;    // of this step
  double rays_per_second = 0.0;
  std::string detail;  // "12/1000 spp"
};
using BenchProgressFn = std::function<void(const BenchProgress&)>;

// Throws ot::Error for bad options or no OpenGL; problems of single runs are recorded.
BenchResults run_bench(const BenchOptions& options, const std::atomic<bool>& stop, const BenchProgressFn& progress);

// Why a finished benchmark measured nothing at all (every run, ray cast and scaling point
// failed: the first failure's note, e.g. a missing model), or "" when it measured something.
std::string nothing_measured(const BenchResults& results);

// The octree parameter sweep (`octrace bench --sweep-octree`).
struct SweepOptions : RunOptions {
  SweepOptions() {
    budget_seconds = 10.0;  // path tracing per point
    diffuse_rays = 1 << 18;
    repeats = 1;
    rounds = 2;  // each point keeps its best
  }
  std::vector<std::string> scenes{"bunny", "deer", "dragon"};
  std::vector<int> leaf_sizes{4, 8, 16, 32, 64};
  std::vector<int> max_depths{8, 10, 12, 14, 16};
};
void apply_quick(SweepOptions& o);
SweepResults run_sweep(const SweepOptions& options, const std::atomic<bool>& stop, const BenchProgressFn& progress);

}  // namespace ot::bench
