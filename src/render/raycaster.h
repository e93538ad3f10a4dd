// RayCaster: answers a buffer of rays on the GPU with the raycast.comp kernel of the
// chosen accelerator, in batches so that no dispatch runs long.
#pragma once
#include <vector>

#include "render/renderer.h"
#include "render/scene_buffers.h"

namespace ot {

struct RaycastResult {
  std::vector<gpu::HitRecord> hits;
  double seconds = 0.0;  // wall time of the dispatches, upload and read-back excluded
  std::uint64_t rays_hit = 0;
  std::uint64_t truncated = 0;  // rays whose traversal the driver cut short (see intersect.glsl)
};

class RayCaster {
public:
  // texel_fetch false: the kernel reads storage buffers only; specialize false: it keeps its
  // sphere code in a scene without spheres (see SceneBuffers).
  RayCaster(const gpu::GlInfo& gl, const GpuScene& scene, const Accel& accel, bool texel_fetch = true,
            bool specialize = true);
  // Throws ot::Error if the driver cut loops short, unless allow_truncated (for tests).
  RaycastResult cast(const std::vector<gpu::RayQuery>& rays, bool any_hit, int repeats = 1,
                     bool allow_truncated = false);
  std::uint64_t gpu_bytes() const { return buffers_.bytes(); }
  bool texel_fetch() const { return buffers_.texel_fetch(); }
  bool sphere_free() const { return buffers_.sphere_free(); }

private:
  SceneBuffers buffers_;
};

}  // namespace ot
