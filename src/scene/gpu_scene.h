// GpuScene: the scene flattened into the arrays the kernels read (shaders/layout.h):
// triangles, their vertex normals, spheres, materials and the emissive primitives.
#pragma once
#include <cstdint>
#include <vector>

#include "image/texture.h"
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
  // Scenes with a PBR material only (has_pbr): a PbrMaterial per material (zero for the
  // others), the vertex attributes of every triangle, and the textures.
  std::vector<gpu::PbrMaterial> pbr;
  std::vector<gpu::TriangleAttributes> attributes;
  TexturePack textures;
  bool alpha = false;  // a PBR material is alpha MASK or BLEND: the kernels test coverage
  // The environment light, or null; hidden: camera rays see the background instead.
  std::shared_ptr<const EnvironmentMap> environment;
  bool environment_hidden = false;

  bool has_pbr() const { return !pbr.empty(); }

  std::uint32_t prim_count() const { return static_cast<std::uint32_t>(triangles.size() + spheres.size()); }
  // Bytes of the arrays above as uploaded (the accelerator's come on top).
  std::uint64_t bytes() const;
  // Whether a primitive can be hit at all (degenerate triangles cannot).
  bool valid_prim(std::uint32_t prim) const;
  Aabb prim_bounds(std::uint32_t prim) const;
};

// Throws ot::Error naming the scene file if its textures exceed max_texture_bytes.
GpuScene build_gpu_scene(const Scene& scene, std::size_t max_texture_bytes = kDefaultTextureBytes);
// The PBR arrays of a scene with PBR materials (gpu_pbr.cpp; build_gpu_scene calls it).
void build_gpu_pbr(GpuScene& gpu, const Scene& scene, std::size_t max_texture_bytes);
// The PbrMaterial array (and the alpha flag) from the scene's materials.
void convert_pbr_materials(GpuScene& gpu, const Scene& scene);
// Rewrites one object's vertex attributes (tangents follow its transform).
void write_object_attributes(GpuScene& gpu, const Scene& scene, std::size_t object);
// Rewrites the materials, the PBR materials and the light table after the scene's
// materials changed (textures and vertex attributes stay); false, and nothing changed,
// where that is not enough (a material became PBR or stopped being one): build anew.
bool update_gpu_materials(GpuScene& gpu, const Scene& scene);
// Rewrites one object's primitives after Scene::set_transform, and the light table.
void update_gpu_object(GpuScene& gpu, const Scene& scene, std::size_t object);

// The camera and image part of the kernels' parameters (accelerator bounds are filled by
// the renderer).
gpu::FrameParams make_frame_params(const Scene& scene, const GpuScene& gpu, int width, int height, int max_depth,
                                   std::uint32_t seed);

}  // namespace ot
