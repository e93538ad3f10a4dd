#include "accel/cpu_trace.h"

#include <chrono>

namespace ot {
namespace {

void bind_scene(glsl::SceneKernel& k, const GpuScene& scene, const Accel& accel) {
  k.triangles = scene.triangles;
  k.spheres = scene.spheres;
  k.params.num_triangles = static_cast<std::uint32_t>(scene.triangles.size());
  k.params.num_spheres = static_cast<std::uint32_t>(scene.spheres.size());
  k.params.accel_min = accel.bounds.empty() ? vec3(0.0f) : accel.bounds.min;
  k.params.accel_max = accel.bounds.empty() ? vec3(0.0f) : accel.bounds.max;
}

}  // namespace

CpuTracer::CpuTracer(const GpuScene& scene, const Accel& accel) : kind_(accel.kind) {
  if (accel.kind == AccelKind::Octree) {
    glsl::OctreeKernel k;
    bind_scene(k, scene, accel);
    k.octree_nodes = accel.octree_nodes;
    k.prim_indices = accel.prim_indices;
    kernel_ = k;
  } else if (accel.kind == AccelKind::Bvh) {
    glsl::BvhKernel k;
    bind_scene(k, scene, accel);
    k.bvh_nodes = accel.bvh_nodes;
    k.prim_indices = accel.prim_indices;
    kernel_ = k;
  } else {
    glsl::BruteKernel k;
    bind_scene(k, scene, accel);
    kernel_ = k;
  }
}

gpu::HitRecord CpuTracer::closest(const gpu::RayQuery& r) const {
  return std::visit(
      [&](auto& k) {
        auto hit = k.trace_closest(r.origin, r.dir, r.tmin, r.tmax);
        return gpu::HitRecord{hit.t, hit.prim, hit.uv.x, hit.uv.y};
      },
      kernel_);
}

bool CpuTracer::any(const gpu::RayQuery& r) const {
  return std::visit([&](auto& k) { return k.trace_any(r.origin, r.dir, r.tmin, r.tmax); }, kernel_);
}

CpuCast cast_on_cpu(const CpuTracer& tracer, const std::vector<gpu::RayQuery>& rays) {
  CpuCast c;
  c.prims.reserve(rays.size());
  const auto start = std::chrono::steady_clock::now();
  for (const gpu::RayQuery& r : rays) c.prims.push_back(tracer.closest(r).prim);
  c.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  for (std::uint32_t prim : c.prims) c.rays_hit += prim != OT_NO_PRIM;
  return c;
}

}  // namespace ot
