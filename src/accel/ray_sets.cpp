#include "accel/ray_sets.h"

#include <algorithm>

#include "shaders/kernels.h"

namespace ot {

std::vector<gpu::RayQuery> make_primary_rays(const Scene& scene, const GpuScene& gpu, int width, int height,
                                             std::uint32_t seed) {
  glsl::SceneKernel k;
  k.params = make_frame_params(scene, gpu, width, height, 0, seed);
  std::vector<gpu::RayQuery> rays;
  rays.reserve(static_cast<std::size_t>(width) * static_cast<std::size_t>(height));
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      glsl::Functions::Sampler smp = k.sampler_start(seed, static_cast<std::uint32_t>(y * width + x), 0u);
      vec2 jitter = k.sampler_2d(smp, OT_DIM_PIXEL);
      vec3 d = k.camera_direction(vec2(static_cast<float>(x), static_cast<float>(y)) + jitter);
      rays.push_back({k.camera_origin(d), 0.0f, d, kInf});
    }
  }
  return rays;
}

std::vector<gpu::RayQuery> make_diffuse_rays(const GpuScene& gpu, std::size_t count, std::uint32_t seed) {
  glsl::SceneKernel k;
  k.triangles = gpu.triangles;
  k.spheres = gpu.spheres;
  std::vector<double> cdf;
  std::vector<std::uint32_t> prims;
  double total = 0.0;
  for (std::uint32_t i = 0; i < gpu.prim_count(); ++i) {
    if (!gpu.valid_prim(i)) continue;
    double area;
    if (i < gpu.triangles.size()) {
      area = 0.5 * static_cast<double>(glm::length(glm::cross(gpu.triangles[i].e1, gpu.triangles[i].e2)));
    } else {
      double r = gpu.spheres[i - gpu.triangles.size()].radius;
      area = 4.0 * M_PI * r * r;
    }
    if (!(area > 0.0) || !std::isfinite(area)) continue;
    total += area;
    cdf.push_back(total);
    prims.push_back(i);
  }
  std::vector<gpu::RayQuery> rays;
  if (prims.empty()) return rays;
  rays.reserve(count);
  for (std::size_t i = 0; i < count; ++i) {
    std::uint32_t state = k.rng_init(seed, static_cast<std::uint32_t>(i), 0x5EEDu);
    double pick = static_cast<double>(k.rng_next(state)) * total;
    std::size_t j =
        std::min<std::size_t>(std::upper_bound(cdf.begin(), cdf.end(), pick) - cdf.begin(), prims.size() - 1);
    std::uint32_t prim = prims[j];
    vec3 p, n;
    if (prim < gpu.triangles.size()) {
      const gpu::Triangle& t = gpu.triangles[prim];
      vec2 b = k.sample_uniform_triangle(k.rng_next2(state));
      p = t.v0 + b.x * t.e1 + b.y * t.e2;
      n = glm::normalize(glm::cross(t.e1, t.e2));
    } else {
      const gpu::Sphere& s = gpu.spheres[prim - gpu.triangles.size()];
      n = k.sample_uniform_sphere(k.rng_next2(state));
      p = s.center + s.radius * n;
    }
    if (k.rng_next(state) < 0.5f) n = -n;
    vec3 d = k.local_to_world(k.sample_cosine_hemisphere(k.rng_next2(state)), n);
    rays.push_back({k.offset_ray_origin(p, n), 0.0f, d, kInf});
  }
  return rays;
}

}  // namespace ot
