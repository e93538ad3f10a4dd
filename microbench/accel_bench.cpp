// Micro-benchmarks of the accelerators' CPU side: building the octree and the BVH of the
// thesis's scenes, and moving the dragon (transform, GPU arrays, rebuild), which the
// viewer does on every drag. Run: build/release/microbench/octrace_micro_bench
#include <benchmark/benchmark.h>

#include <map>

#include "accel/accel.h"
#include "scene/gpu_scene.h"

namespace ot {
namespace {

const Scene& scene(const char* name) {
  static std::map<std::string, Scene> cache;
  auto it = cache.find(name);
  if (it == cache.end()) it = cache.emplace(name, load_scene(std::string(OCTRACE_SCENE_DIR) + "/" + name)).first;
  return it->second;
}

void build(benchmark::State& state, const char* name, AccelKind kind) {
  GpuScene gpu = build_gpu_scene(scene(name));
  AccelParams params;
  params.octree.threads = params.bvh.threads = static_cast<int>(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(build_accel(kind, gpu, params));
  state.counters["triangles"] = static_cast<double>(gpu.triangles.size());
}

// Moving the last object (the model) and rebuilding: what the viewer does on a drag.
void move(benchmark::State& state, const char* name, AccelKind kind) {
  Scene s = scene(name);
  GpuScene gpu = build_gpu_scene(s);
  const std::size_t model = s.objects.size() - 1;
  Transform t = s.objects[model].transform;
  for (auto _ : state) {
    t.translate.x += 1.0f;
    s.set_transform(model, t);
    update_gpu_object(gpu, s, model);
    benchmark::DoNotOptimize(build_accel(kind, gpu));
  }
}

// Argument: build threads (0: all cores; 1 measures the total work).
BENCHMARK_CAPTURE(build, octree_bunny, "cornell-bunny.json", AccelKind::Octree)->Arg(0)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(build, octree_dragon, "cornell-dragon.json", AccelKind::Octree)
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(build, bvh_dragon, "cornell-dragon.json", AccelKind::Bvh)
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(move, octree_dragon, "cornell-dragon.json", AccelKind::Octree)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(move, bvh_dragon, "cornell-dragon.json", AccelKind::Bvh)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace ot

BENCHMARK_MAIN();
