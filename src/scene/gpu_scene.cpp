#include "scene/gpu_scene.h"

#include <cmath>

#include "core/error.h"
#include "shaders/kernels.h"

namespace ot {
namespace {

bool encode_normals(const WorldTriangle& t, gpu::TriangleNormals& out) {
  glsl::Functions f;
  std::uint32_t packed[3];
  for (int k = 0; k < 3; ++k) {
    float len = glm::length(t.n[k]);
    if (!std::isfinite(len) || len < 1e-12f) return false;
    packed[k] = f.oct_encode(t.n[k] / len);
  }
  out = {packed[0], packed[1], packed[2], 0u};
  return true;
}

gpu::Triangle convert_triangle(const WorldTriangle& t, bool& degenerate) {
  degenerate = degenerate_triangle(t.p[0], t.p[1], t.p[2]);
  if (degenerate) return {vec3(0.0f), t.material, vec3(0.0f), t.object, vec3(0.0f), 0u};
  return {t.p[0], t.material, t.p[1] - t.p[0], t.object, t.p[2] - t.p[0], 0u};
}

void write_triangle(GpuScene& gpu, const WorldTriangle& t, std::size_t i) {
  bool degenerate = false;
  gpu.triangles[i] = convert_triangle(t, degenerate);
  gpu.normals[i] = {};
  if (degenerate) ++gpu.degenerate;
  if (!degenerate && t.vertex_normals && encode_normals(t, gpu.normals[i]))
    gpu.triangles[i].flags |= OT_TRI_HAS_NORMALS;
}

// Luminance as the shaders weigh lights (sampling.glsl).
float luminance(vec3 c) { return glsl::Functions{}.luminance(c); }

void build_lights(GpuScene& gpu) {
  gpu.lights.clear();
  std::vector<double> power;
  auto add = [&](std::uint32_t prim, double area, const gpu::Material& m) {
    double p = area * static_cast<double>(luminance(m.emission));
    if (p > 0.0 && std::isfinite(p)) {
      gpu.lights.push_back({prim, 0.0f});
      power.push_back(p);
    }
  };
  for (std::uint32_t i = 0; i < gpu.triangles.size(); ++i) {
    const gpu::Triangle& t = gpu.triangles[i];
    add(i, 0.5 * static_cast<double>(glm::length(glm::cross(t.e1, t.e2))), gpu.materials[t.material]);
  }
  for (std::uint32_t i = 0; i < gpu.spheres.size(); ++i) {
    const gpu::Sphere& s = gpu.spheres[i];
    add(static_cast<std::uint32_t>(gpu.triangles.size()) + i,
        4.0 * M_PI * static_cast<double>(s.radius) * static_cast<double>(s.radius), gpu.materials[s.material]);
  }
  double total = 0.0;
  for (double p : power) total += p;
  double running = 0.0;
  for (std::size_t i = 0; i < power.size(); ++i) {
    running += power[i];
    gpu.lights[i].cdf = static_cast<float>(running / total);
  }
  if (!gpu.lights.empty()) gpu.lights.back().cdf = 1.0f;
  gpu.light_power = static_cast<float>(total);
}

void convert_materials(GpuScene& gpu, const Scene& scene) {
  gpu.materials.clear();
  for (const Material& m : scene.materials) {
    gpu.materials.push_back({m.albedo, static_cast<std::uint32_t>(m.type), m.emission, m.ior});
  }
  if (gpu.materials.empty()) gpu.materials.push_back({vec3(0.8f), OT_MAT_DIFFUSE, vec3(0.0f), 1.5f});
}

}  // namespace

bool GpuScene::valid_prim(std::uint32_t prim) const {
  if (prim >= triangles.size()) return prim < prim_count();
  const gpu::Triangle& t = triangles[prim];
  return t.e1 != vec3(0.0f) || t.e2 != vec3(0.0f);
}

std::uint64_t GpuScene::bytes() const {
  return triangles.size() * sizeof(gpu::Triangle) + normals.size() * sizeof(gpu::TriangleNormals) +
         spheres.size() * sizeof(gpu::Sphere) + materials.size() * sizeof(gpu::Material) +
         lights.size() * sizeof(gpu::Light) + pbr.size() * sizeof(gpu::PbrMaterial) +
         attributes.size() * sizeof(gpu::TriangleAttributes) + textures.bytes() +
         (environment ? environment->bytes() : 0);
}

Aabb GpuScene::prim_bounds(std::uint32_t prim) const {
  Aabb b;
  if (prim < triangles.size()) {
    const gpu::Triangle& t = triangles[prim];
    b.grow(t.v0);
    b.grow(t.v0 + t.e1);
    b.grow(t.v0 + t.e2);
  } else {
    const gpu::Sphere& s = spheres[prim - triangles.size()];
    b.grow(s.center - vec3(s.radius));
    b.grow(s.center + vec3(s.radius));
  }
  return b;
}

bool update_gpu_materials(GpuScene& gpu, const Scene& scene) {
  bool pbr = false;
  for (const Material& m : scene.materials) pbr = pbr || m.type == MaterialType::Pbr;
  if (pbr != gpu.has_pbr()) return false;
  convert_materials(gpu, scene);
  if (pbr) convert_pbr_materials(gpu, scene);
  build_lights(gpu);
  return std::isfinite(gpu.light_power);
}

GpuScene build_gpu_scene(const Scene& scene, std::size_t max_texture_bytes) {
  GpuScene gpu;
  convert_materials(gpu, scene);
  const auto& tris = scene.triangles();
  gpu.triangles.resize(tris.size());
  gpu.normals.resize(tris.size());
  for (std::size_t i = 0; i < tris.size(); ++i) write_triangle(gpu, tris[i], i);
  for (const WorldSphere& s : scene.spheres())
    gpu.spheres.push_back({s.center, s.radius, s.material, s.object, 0u, 0u});
  build_lights(gpu);
  build_gpu_pbr(gpu, scene, max_texture_bytes);
  gpu.environment = scene.environment.map;
  gpu.environment_hidden = !scene.environment.visible;
  // Light sampling divides by the total in single precision (lights.glsl).
  if (!std::isfinite(gpu.light_power)) {
    throw Error(scene.file.string(),
                "the lights' total power (emission luminance x area) is beyond single precision "
                "(about 3e38): lower the emission or the emitters' size");
  }
  return gpu;
}

void update_gpu_object(GpuScene& gpu, const Scene& scene, std::size_t object) {
  const auto& tris = scene.triangles();
  const std::uint32_t first = scene.first_triangle(object);
  const std::uint32_t count = scene.triangle_count(object);
  for (std::uint32_t i = first; i < first + count; ++i) {
    if (!gpu.valid_prim(i)) --gpu.degenerate;
    write_triangle(gpu, tris[i], i);
  }
  for (std::size_t i = 0; i < scene.spheres().size(); ++i) {
    const WorldSphere& s = scene.spheres()[i];
    if (s.object == object) gpu.spheres[i] = {s.center, s.radius, s.material, s.object, 0u, 0u};
  }
  write_object_attributes(gpu, scene, object);
  build_lights(gpu);
}

gpu::FrameParams make_frame_params(const Scene& scene, const GpuScene& gpu, int width, int height, int max_depth,
                                   std::uint32_t seed) {
  const Camera& cam = scene.camera;
  vec3 forward = glm::normalize(cam.look_at - cam.position);
  vec3 right = glm::normalize(glm::cross(forward, cam.up));
  vec3 up = glm::cross(right, forward);
  float tan_half = std::tan(glm::radians(cam.fov_y) * 0.5f);
  float aspect = static_cast<float>(width) / static_cast<float>(height);
  gpu::FrameParams p{};
  p.cam_position = cam.position;
  p.near_clip = cam.near_clip;
  p.cam_forward = forward;
  p.cam_right = right * (tan_half * aspect);
  p.cam_up = up * tan_half;
  p.image_width = static_cast<std::uint32_t>(width);
  p.image_height = static_cast<std::uint32_t>(height);
  p.max_depth = static_cast<std::uint32_t>(max_depth);
  p.background = scene.background;
  p.seed = seed;
  p.num_triangles = static_cast<std::uint32_t>(gpu.triangles.size());
  p.num_spheres = static_cast<std::uint32_t>(gpu.spheres.size());
  p.num_lights = static_cast<std::uint32_t>(gpu.lights.size());
  p.light_power = gpu.light_power;
  p.selected_object = OT_NO_OBJECT;
  if (gpu.environment && gpu.environment_hidden) p.flags |= OT_FLAG_ENV_HIDDEN;
  p.aperture_radius = cam.aperture_radius;
  p.focus_distance = cam.focus();
  p.pixel_spread = 2.0f * tan_half / static_cast<float>(height);
  return p;
}

}  // namespace ot
