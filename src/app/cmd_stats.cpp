// octrace stats SCENE.json: builds the accelerator on the CPU and reports its shape.
#include <fmt/format.h>

#include <chrono>
#include <nlohmann/json.hpp>

#include "accel/accel.h"
#include "app/commands.h"
#include "app/options.h"
#include "core/error.h"
#include "scene/gpu_scene.h"

namespace ot::app {
namespace {

struct StatsFlags {
  std::string scene;
  std::string accel = "octree";
  bool json = false;
  AccelFlags accel_flags;
};

}  // namespace

std::function<int()> add_stats_command(CLI::App& c) {
  auto f = std::make_shared<StatsFlags>();
  c.add_option("scene", f->scene, "Scene file (JSON)")->required();
  c.add_option("--accel", f->accel, "Accelerator: octree, bvh or none")->capture_default_str();
  c.add_flag("--json", f->json, "Print JSON instead of a table");
  add_accel_flags(c, f->accel_flags);
  return [f] {
    AccelKind kind = parse_accel(f->accel);
    const auto start = std::chrono::steady_clock::now();
    Scene scene = load_scene(f->scene);
    GpuScene gpu = build_gpu_scene(scene);
    const double load_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    Accel accel = build_accel(kind, gpu, f->accel_flags.params());
    const AccelStats& s = accel.stats;
    nlohmann::ordered_json j;
    j["accel"] = std::string(accel_name(kind));
    j["triangles"] = gpu.triangles.size();
    j["spheres"] = gpu.spheres.size();
    j["nodes"] = s.nodes;
    j["leaves"] = s.leaves;
    j["empty_leaves"] = s.empty_leaves;
    j["height"] = s.height;
    j["references"] = s.references;
    j["root_list"] = s.root_list;
    j["max_leaf"] = s.max_leaf;
    j["bytes"] = s.bytes;
    j["geometry_bytes"] = gpu.bytes();  // everything build_gpu_scene made, textures included
    j["pbr_materials"] = gpu.pbr.size();
    j["textures"] = gpu.textures.textures.size();
    j["texture_bytes"] = gpu.textures.bytes();
    j["environment_bytes"] = gpu.environment ? gpu.environment->bytes() : 0;
    // What the GPU holds per triangle: geometry and the accelerator.
    j["gpu_bytes_per_triangle"] =
        gpu.triangles.empty() ? 0.0
                              : static_cast<double>(gpu.bytes() + s.bytes) / static_cast<double>(gpu.triangles.size());
    j["build_seconds"] = s.build_seconds;
    j["skipped_degenerate"] = s.skipped_degenerate;
    j["load_seconds"] = load_seconds;  // the scene file and its meshes, to world-space arrays
    if (f->json) {
      std::printf("%s\n", j.dump(2).c_str());
      return 0;
    }
    for (const auto& [key, value] : j.items()) std::printf("%-20s %s\n", key.c_str(), value.dump().c_str());
    return 0;
  };
}

}  // namespace ot::app
