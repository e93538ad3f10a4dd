// GpuScene: the scene flattened into the arrays the kernels read (shaders/layout.h):
// triangles, their vertex normals, spheres, materials and the emissive primitives.
#pragma once
#include <cstdint>
#include <vector>

#include "scene/scene.h"
#include "shaders/layout.h"

namespace ot {

struct GpuScene {
  std::vector<gpu::Triangle> triangles;
  std::vector<gpu::TriangleNormals> normals;  // one per triangle
  std::vector<gpu::Sphere> spheres;
  std::vector<gpu::Material> materials;
  std::vector<gpu::Light> lights;
  float light_power = 0.0f;  // sum of area x luminance over lights
  // Zero-area, NaN or infinite triangles, stored unhittable (all-zero edges). They keep
  // their slots so that primitive ids stay the scene's triangle indices: an object's edit
  // rewrites its range in place, and an edit may make a triangle degenerate or whole again.
  // The accelerators never reference them; only brute force tests them (and rejects them).
  std::uint32_t degenerate = 0;

  std::uint32_t prim_count() const { return static_cast<std::uint32_t>(triangles.size() + spheres.size()); }
  // Bytes of the arrays above as uploaded (the accelerator's come on top).
  std::uint64_t bytes() const;
  // Whether a primitive can be hit at all (degenerate triangles cannot).
  bool valid_prim(std::uint32_t prim) const;
  Aabb prim_bounds(std::uint32_t prim) const;
};

GpuScene build_gpu_scene(const Scene& scene);
// Rewrites one object's primitives after Scene::set_transform, and the light table.
void update_gpu_object(GpuScene& gpu, const Scene& scene, std::size_t object);

// The camera and image part of the kernels' parameters (accelerator bounds are filled by
// the renderer).
gpu::FrameParams make_frame_params(const Scene& scene, const GpuScene& gpu, int width, int height, int max_depth,
                                   std::uint32_t seed);

}  // namespace ot
