#include "viewer/picking.h"

#include "shaders/kernels.h"

namespace ot::viewer {

gpu::RayQuery pixel_ray(const Scene& scene, const GpuScene& gpu, int width, int height, vec2 pos) {
  glsl::SceneKernel k;
  k.params = make_frame_params(scene, gpu, width, height, 0, 0);
  vec3 d = k.camera_direction(pos);
  return {k.camera_origin(d), 0.0f, d, kInf};
}

std::uint32_t prim_object(const GpuScene& gpu, std::uint32_t prim) {
  if (prim < gpu.triangles.size()) return gpu.triangles[prim].object;
  const std::size_t s = prim - gpu.triangles.size();
  return s < gpu.spheres.size() ? gpu.spheres[s].object : OT_NO_OBJECT;
}

Pick pick(const CpuTracer& tracer, const GpuScene& gpu, const gpu::RayQuery& ray) {
  gpu::HitRecord h = tracer.closest(ray);
  Pick p;
  if (h.prim == OT_NO_PRIM) return p;
  p.prim = h.prim;
  p.object = prim_object(gpu, h.prim);
  p.t = h.t;
  p.point = ray.origin + h.t * ray.dir;
  return p;
}

}  // namespace ot::viewer
