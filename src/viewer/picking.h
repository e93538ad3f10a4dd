// Picking: the ray through a point of the image, made by the camera code the kernels run
// (camera.glsl through glsl::SceneKernel), traced on the CPU through the same
// accelerator the GPU uses (CpuTracer), so a click selects exactly what the image shows.
#pragma once
#include <cstdint>

#include "accel/cpu_trace.h"
#include "scene/gpu_scene.h"
#include "scene/scene.h"

namespace ot::viewer {

// The camera ray through image position `pos` (pixels, y down, (0, 0) the top-left corner
// of a width x height image); pixel centres are at +0.5.
gpu::RayQuery pixel_ray(const Scene& scene, const GpuScene& gpu, int width, int height, vec2 pos);

// The object a primitive belongs to.
std::uint32_t prim_object(const GpuScene& gpu, std::uint32_t prim);

struct Pick {
  std::uint32_t object = OT_NO_OBJECT;
  std::uint32_t prim = OT_NO_PRIM;
  float t = kInf;
  vec3 point{0.0f};  // world-space hit point
  bool hit() const { return object != OT_NO_OBJECT; }
};

Pick pick(const CpuTracer& tracer, const GpuScene& gpu, const gpu::RayQuery& ray);

}  // namespace ot::viewer
