// octrace raycast SCENE.json: traces a fixed, seeded set of rays with one or more
// accelerators, without shading, and reports rays per second (traversal alone).
#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "accel/cpu_trace.h"
#include "accel/ray_sets.h"
#include "app/commands.h"
#include "app/options.h"
#include "core/error.h"
#include "gpu/context.h"
#include "render/raycaster.h"

namespace ot::app {
namespace {

struct RaycastFlags {
  std::string scene;
  std::string rays = "primary";
  std::vector<std::string> accels{"octree"};
  std::size_t count = 1 << 20;
  int width = 0, height = 0;
  std::uint32_t seed = 1;
  int repeat = 3;
  bool cpu = false;
  bool json = false;
  AccelFlags accel_flags;
};

constexpr std::size_t kMaxRays = std::size_t(1) << 26;

void check_ray_flags(const RaycastFlags& f, const CLI::App& c) {
  if (f.rays != "primary" && f.rays != "diffuse") {
    throw Error("--rays", fmt::format("unknown ray set \"{}\" (expected primary or diffuse)", f.rays));
  }
  if (f.rays == "primary" && c.count("--count") > 0)
    throw Error("--count", "applies to diffuse rays (primary rays are one per pixel: --width, --height)");
  for (const char* flag : {"--width", "--height"}) {
    if (f.rays == "diffuse" && c.count(flag) > 0)
      throw Error(flag, "applies to primary rays (diffuse rays are counted by --count)");
  }
}

std::vector<gpu::RayQuery> make_rays(const RaycastFlags& f, const Scene& scene, const GpuScene& gpu) {
  int w = f.width > 0 ? f.width : scene.render.width, h = f.height > 0 ? f.height : scene.render.height;
  if (f.rays == "primary" && static_cast<std::size_t>(w) * static_cast<std::size_t>(h) > kMaxRays) {
    throw Error("--width x --height",
                fmt::format("{}x{} primary rays are more than a ray set holds ({})", w, h, kMaxRays));
  }
  std::vector<gpu::RayQuery> rays =
      f.rays == "primary" ? make_primary_rays(scene, gpu, w, h, f.seed) : make_diffuse_rays(gpu, f.count, f.seed);
  if (rays.empty()) throw Error(f.scene, "has no surface to cast diffuse rays from");
  return rays;
}

// The CPU's cast of the same rays, and the work per ray its traversal counts.
WorkSummary add_cpu_results(nlohmann::ordered_json& j, const GpuScene& gpu, const Accel& accel,
                            const std::vector<gpu::RayQuery>& rays) {
  CpuTracer tracer(gpu, accel);
  CpuCast cpu = cast_on_cpu(tracer, rays);
  j["cpu_rays_per_second"] = static_cast<double>(rays.size()) / cpu.seconds;
  j["cpu_rays_hit"] = cpu.rays_hit;
  WorkSummary work = count_work(tracer, rays, kWorkLanes, kWorkRays);
  j["work_rays"] = work.rays;
  j["steps_per_ray"] = work.steps_per_ray;
  j["tests_per_ray"] = work.tests_per_ray;
  j["lanes"] = work.lanes;
  j["busy_steps"] = work.busy_steps;
  j["busy_tests"] = work.busy_tests;
  return work;
}

void print_result(const std::string& name, const nlohmann::ordered_json& j, const RaycastResult& r, std::size_t rays,
                  const WorkSummary* work) {
  std::printf("%-7s %12.3f Mrays/s  (%zu rays, %llu hit, %.3f s)%s\n", name.c_str(),
              static_cast<double>(rays) / r.seconds / 1e6, rays, static_cast<unsigned long long>(r.rays_hit), r.seconds,
              work ? fmt::format("  cpu {:.3f} Mrays/s", j["cpu_rays_per_second"].get<double>() / 1e6).c_str() : "");
  if (work) {
    std::printf(
        "        %.2f steps and %.2f tests per ray; %d-lane groups keep %.0f %% of step slots, %.0f %% of test "
        "slots busy\n",
        work->steps_per_ray, work->tests_per_ray, work->lanes, 100.0 * work->busy_steps, 100.0 * work->busy_tests);
  }
}

// One accelerator: built, its GPU cast timed (and the CPU's, with --cpu), reported.
nlohmann::ordered_json cast_with(const RaycastFlags& f, const std::string& name, const gpu::GlInfo& gl,
                                 const GpuScene& gpu, const std::vector<gpu::RayQuery>& rays) {
  Accel accel = build_accel(parse_accel(name), gpu, f.accel_flags.params());
  RayCaster caster(gl, gpu, accel);
  RaycastResult r = caster.cast(rays, false, f.repeat);
  nlohmann::ordered_json j;
  j["accel"] = name;
  j["seconds"] = r.seconds;
  j["rays_per_second"] = static_cast<double>(rays.size()) / r.seconds;
  j["rays_hit"] = r.rays_hit;
  j["build_seconds"] = accel.stats.build_seconds;
  j["accel_bytes"] = accel.stats.bytes;
  WorkSummary work;
  if (f.cpu) work = add_cpu_results(j, gpu, accel, rays);
  if (!f.json) print_result(name, j, r, rays.size(), f.cpu ? &work : nullptr);
  return j;
}

}  // namespace

std::function<int()> add_raycast_command(CLI::App& c) {
  auto f = std::make_shared<RaycastFlags>();
  c.add_option("scene", f->scene, "Scene file (JSON)")->required();
  c.add_option("--rays", f->rays, "primary (camera rays) or diffuse (from random surface points)")
      ->capture_default_str();
  c.add_option("--accel", f->accels, "Accelerators to compare: none, octree, bvh (repeatable)")->capture_default_str();
  c.add_option("--count", f->count, "Number of diffuse rays")
      ->check(CLI::Range(std::size_t(1), kMaxRays))
      ->capture_default_str();
  c.add_option("--width", f->width, "Image width for primary rays (default: the scene's)")->check(CLI::Range(1, 32768));
  c.add_option("--height", f->height, "Image height for primary rays")->check(CLI::Range(1, 32768));
  c.add_option("--seed", f->seed, "Seed of the ray set")->capture_default_str();
  c.add_option("--repeat", f->repeat, "Timed repetitions (the mean is reported)")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  c.add_flag("--cpu", f->cpu,
             "Also trace on the CPU (the shared traversal code, one thread), and count steps and tests per ray");
  c.add_flag("--json", f->json, "Print JSON");
  add_accel_flags(c, f->accel_flags);
  return [f, &c] {
    check_ray_flags(*f, c);
    Scene scene = load_scene(f->scene);
    GpuScene gpu = build_gpu_scene(scene);
    std::vector<gpu::RayQuery> rays = make_rays(*f, scene, gpu);
    gpu::HeadlessContext context;
    nlohmann::ordered_json out;
    out["scene"] = f->scene;
    out["rays"] = f->rays;
    out["count"] = rays.size();
    out["renderer"] = context.info().renderer;
    for (const std::string& name : f->accels) out["results"].push_back(cast_with(*f, name, context.info(), gpu, rays));
    if (f->json) std::printf("%s\n", out.dump(2).c_str());
    return 0;
  };
}

}  // namespace ot::app
