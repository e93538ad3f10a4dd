// CpuTracer: closest-hit and any-hit queries on the CPU through the very GLSL traversal
// code of the chosen accelerator (shaders/kernels.h). Used by the equivalence tests, by
// picking in the viewer, and as the CPU reference of `octrace raycast`.
#pragma once
#include <cstdint>
#include <span>
#include <variant>
#include <vector>

#include "accel/accel.h"
#include "accel/counting_kernels.h"
#include "accel/ray_work.h"

namespace ot {

class CpuTracer {
public:
  // scene and accel must outlive the tracer.
  CpuTracer(const GpuScene& scene, const Accel& accel);

  // With `work`, the traversal's steps and tests are counted into it.
  gpu::HitRecord closest(const gpu::RayQuery& ray, RayWork* work = nullptr) const;
  bool any(const gpu::RayQuery& ray, RayWork* work = nullptr) const;
  AccelKind kind() const { return kind_; }

private:
  AccelKind kind_;
  // The GLSL functions compile as non-const members; they change no state.
  mutable std::variant<glsl::BruteKernel, glsl::OctreeKernel, glsl::BvhKernel> kernel_;
  // The same code with its work hooks counting (kernels.h), for closest(ray, work).
  mutable std::variant<glsl::CountingBruteKernel, glsl::CountingOctreeKernel, glsl::CountingBvhKernel> counting_;
};

// Closest hits of `rays` traced one after the other on this thread, timed: the CPU side
// of the ray-casting measurements (`octrace raycast --cpu`, the bench's "-cpu" rows).
struct CpuCast {
  double seconds = 0.0;
  std::uint64_t rays_hit = 0;
  std::vector<std::uint32_t> prims;  // the primitive each ray hit (OT_NO_PRIM: none)
};
CpuCast cast_on_cpu(const CpuTracer& tracer, const std::vector<gpu::RayQuery>& rays);

// The work of closest-hit queries (untimed: counting costs time), with the lanes'
// occupancy in groups of `lanes` consecutive rays (accel/ray_work.h): evenly spaced groups
// of the set, at most max_rays rays in all.
WorkSummary count_work(const CpuTracer& tracer, std::span<const gpu::RayQuery> rays, int lanes, std::size_t max_rays);

}  // namespace ot
