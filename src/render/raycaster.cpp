#include "render/raycaster.h"

#include <chrono>

#include "core/error.h"

namespace ot {

RayCaster::RayCaster(const gpu::GlInfo& gl, const GpuScene& scene, const Accel& accel, bool texel_fetch,
                     bool specialize)
    : buffers_(gl, texel_fetch, specialize) {
  buffers_.upload_geometry(scene);
  buffers_.upload_accel(accel);
  gpu::FrameParams p{};
  p.num_triangles = static_cast<std::uint32_t>(scene.triangles.size());
  p.num_spheres = static_cast<std::uint32_t>(scene.spheres.size());
  set_accel_params(p, accel);
  buffers_.upload_params(p);
}

RaycastResult RayCaster::cast(const std::vector<gpu::RayQuery>& rays, bool any_hit, int repeats, bool allow_truncated) {
  RaycastResult result;
  result.hits.resize(rays.size());
  gpu::Buffer ray_buffer("ray", rays, buffers_.gl());
  gpu::Buffer hit_buffer("hit", rays.size() * sizeof(gpu::HitRecord), nullptr, buffers_.gl());
  gpu::Buffer counters("counter", OT_COUNTER_COUNT * sizeof(std::uint32_t), nullptr, buffers_.gl());
  const gpu::Program& program = buffers_.program("raycast.comp");
  program.use();
  buffers_.bind();
  ray_buffer.bind(OT_BINDING_RAYS);
  hit_buffer.bind(OT_BINDING_HITS);
  counters.bind(OT_BINDING_COUNTERS);
  glUniform1ui(program.uniform("u_ray_count"), static_cast<GLuint>(rays.size()));
  glUniform1i(program.uniform("u_any_hit"), any_hit ? 1 : 0);
  // Warm-up: one group past the end compiles the kernel and writes nothing.
  glUniform1ui(program.uniform("u_ray_offset"), static_cast<GLuint>(rays.size()));
  glDispatchCompute(1, 1, 1);
  glFinish();
  constexpr std::size_t kBatch = 1 << 18;
  auto start = std::chrono::steady_clock::now();
  for (int r = 0; r < std::max(1, repeats); ++r) {
    for (std::size_t offset = 0; offset < rays.size(); offset += kBatch) {
      std::size_t n = std::min(kBatch, rays.size() - offset);
      glUniform1ui(program.uniform("u_ray_offset"), static_cast<GLuint>(offset));
      glDispatchCompute(static_cast<GLuint>((n + 63) / 64), 1, 1);
    }
  }
  glFinish();
  result.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() / std::max(1, repeats);
  gpu::check_gl("ray casting");
  hit_buffer.download(result.hits.data(), result.hits.size() * sizeof(gpu::HitRecord));
  for (const gpu::HitRecord& h : result.hits) result.rays_hit += h.prim != OT_NO_PRIM;
  std::uint32_t c[OT_COUNTER_COUNT] = {};
  counters.download(c, sizeof(c));
  result.truncated = c[OT_COUNTER_TRUNCATED] / static_cast<std::uint32_t>(std::max(1, repeats));
  if (!allow_truncated) check_loops_finished(c[OT_COUNTER_TRUNCATED], buffers_.gl(), "rays");
  return result;
}

}  // namespace ot
