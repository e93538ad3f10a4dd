// SceneBuffers: the scene and its accelerator on the GPU (one storage buffer per array of
// GpuScene and Accel, plus the parameters), bound at the binding points of layout.h, and
// the compute programs compiled for that accelerator. Shared by the path tracer and the
// ray caster. The traversal's data (triangles, primitive indices, nodes) is also shown as
// buffer textures, read by texel fetches (OT_TEXEL_FETCH, intersect.glsl) wherever every
// view fits the driver's GL_MAX_TEXTURE_BUFFER_SIZE; otherwise, or when texel fetches are
// switched off, the kernels read the storage buffers. For a scene without spheres the
// kernels are compiled without sphere code (OT_NO_SPHERES, intersect.glsl) unless that
// specialisation is switched off. Every variant gives the same answers. The PBR
// materials' code (OT_PBR: textures, vertex attributes, the glTF BSDF; OT_ALPHA: coverage
// tests for cut-outs) and the environment light's (OT_ENVIRONMENT) are compiled only into
// the kernels of scenes that have them, so the thesis's scenes run the kernels they always did.
#pragma once
#include <map>
#include <memory>
#include <string>

#include "accel/accel.h"
#include "gpu/buffer.h"
#include "gpu/program.h"
#include "render/sampler_kind.h"
#include "scene/gpu_scene.h"

namespace ot {

class SceneBuffers {
public:
  explicit SceneBuffers(const gpu::GlInfo& gl, bool allow_texel_fetch = true, bool allow_specialize = true)
      : gl_(gl), allow_texel_fetch_(allow_texel_fetch), allow_specialize_(allow_specialize) {}

  void upload_geometry(const GpuScene& scene);
  // Only the materials, PBR materials and lights (after update_gpu_materials).
  void upload_materials_only(const GpuScene& scene);
  void upload_environment(const GpuScene& scene);  // only the environment map
  void upload_accel(const Accel& accel);
  void upload_params(const gpu::FrameParams& params);
  void bind() const;
  // The program for `file` compiled for the current accelerator (cached).
  const gpu::Program& program(const std::string& file);
  void set_sampler(SamplerKind kind);  // the path tracer's sampler (recompiles on a change)

  std::uint64_t bytes() const;                        // every buffer uploaded
  bool texel_fetch() const { return texel_fetch_; }   // the kernels read by texel fetches
  bool sphere_free() const { return sphere_free_; }   // the kernels hold no sphere code
  AccelKind traversal() const { return traversal_; }  // the kernels' walk (None: brute force)
  bool pbr() const { return pbr_; }                   // the kernels hold the PBR code
  bool environment() const { return environment_; }   // ... the environment light's
  const gpu::GlInfo& gl() const { return gl_; }

private:
  void make_texel_views();

  const gpu::GlInfo& gl_;
  bool allow_texel_fetch_;
  bool allow_specialize_;
  bool texel_fetch_ = false;
  bool sphere_free_ = false;
  void upload_materials(const GpuScene& scene);
  gpu::Buffer params_, triangles_, normals_, spheres_, materials_, lights_, nodes_, indices_;
  gpu::Buffer pbr_materials_, attributes_, texels_, texture_descs_, ggx_energy_, environment_map_;
  bool pbr_ = false, alpha_ = false, environment_ = false;
  gpu::TexelView triangle_texels_, index_texels_, node_texels_;
  AccelKind traversal_ = AccelKind::None;  // the kernels' walk: the accelerator's, or None for an octree of one leaf
  SamplerKind sampler_ = SamplerKind::Sobol;
  std::uint32_t stack_ = 2;
  std::vector<std::uint32_t> root_list_;
  std::uint32_t prims_ = 0;
  std::map<std::string, gpu::Program> programs_;
};

}  // namespace ot
