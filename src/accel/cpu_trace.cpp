#include "accel/cpu_trace.h"

#include <algorithm>
#include <chrono>

namespace ot {
namespace {

template <class Kernel>
Kernel bind(const GpuScene& scene, const Accel& accel) {
  Kernel k;
  k.triangles = scene.triangles;
  k.spheres = scene.spheres;
  k.params.num_triangles = static_cast<std::uint32_t>(scene.triangles.size());
  k.params.num_spheres = static_cast<std::uint32_t>(scene.spheres.size());
  set_accel_params(k.params, accel);
  if constexpr (requires { k.octree_nodes; }) k.octree_nodes = accel.octree_nodes;
  if constexpr (requires { k.bvh_nodes; }) k.bvh_nodes = accel.bvh_nodes;
  if constexpr (requires { k.prim_indices; }) k.prim_indices = accel.prim_indices;
  return k;
}

// Runs `query` on the plain kernel, or with `work` on the counting one.
template <class Plain, class Counting, class Query>
auto run_kernel(Plain& plain, Counting& counting, RayWork* work, Query query) {
  if (!work) return std::visit(query, plain);
  return std::visit(
      [&](auto& k) {
        k.work = work;
        return query(k);
      },
      counting);
}

}  // namespace

CpuTracer::CpuTracer(const GpuScene& scene, const Accel& accel) : kind_(accel.kind) {
  if (accel.kind == AccelKind::Octree) {
    kernel_ = bind<glsl::OctreeKernel>(scene, accel);
    counting_ = bind<glsl::CountingOctreeKernel>(scene, accel);
  } else if (accel.kind == AccelKind::Bvh) {
    kernel_ = bind<glsl::BvhKernel>(scene, accel);
    counting_ = bind<glsl::CountingBvhKernel>(scene, accel);
  } else {
    kernel_ = bind<glsl::BruteKernel>(scene, accel);
    counting_ = bind<glsl::CountingBruteKernel>(scene, accel);
  }
}

gpu::HitRecord CpuTracer::closest(const gpu::RayQuery& r, RayWork* work) const {
  return run_kernel(kernel_, counting_, work, [&](auto& k) {
    auto hit = k.trace_closest(r.origin, r.dir, r.tmin, r.tmax);
    return gpu::HitRecord{hit.t, hit.prim, hit.uv.x, hit.uv.y};
  });
}

bool CpuTracer::any(const gpu::RayQuery& r, RayWork* work) const {
  return run_kernel(kernel_, counting_, work, [&](auto& k) { return k.trace_any(r.origin, r.dir, r.tmin, r.tmax); });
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

WorkSummary count_work(const CpuTracer& tracer, std::span<const gpu::RayQuery> rays, int lanes, std::size_t max_rays) {
  const auto width = static_cast<std::size_t>(std::max(lanes, 1));
  const std::size_t groups = (rays.size() + width - 1) / width;
  const std::size_t keep = std::max<std::size_t>(1, max_rays / width);  // groups counted
  const std::size_t stride = std::max<std::size_t>(1, (groups + keep - 1) / keep);
  std::vector<RayWork> work;
  for (std::size_t g = 0; g < groups; g += stride) {
    for (std::size_t i = g * width; i < std::min(rays.size(), (g + 1) * width); ++i) {
      work.emplace_back();
      tracer.closest(rays[i], &work.back());
    }
  }
  return summarize_work(tracer.kind(), work, lanes);
}

}  // namespace ot
