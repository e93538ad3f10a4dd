// CpuTracer: closest-hit and any-hit queries on the CPU through the very GLSL traversal
// code of the chosen accelerator (shaders/kernels.h). Used by the equivalence tests, by
// picking in the viewer, and as the CPU reference of `octrace raycast`.
#pragma once
#include <variant>

#include "accel/accel.h"
#include "shaders/kernels.h"

namespace ot {

class CpuTracer {
public:
  // scene and accel must outlive the tracer.
  CpuTracer(const GpuScene& scene, const Accel& accel);

  gpu::HitRecord closest(const gpu::RayQuery& ray) const;
  bool any(const gpu::RayQuery& ray) const;
  AccelKind kind() const { return kind_; }

private:
  AccelKind kind_;
  // The GLSL functions compile as non-const members; they change no state.
  mutable std::variant<glsl::BruteKernel, glsl::OctreeKernel, glsl::BvhKernel> kernel_;
};

}  // namespace ot
