#include "render/scene_buffers.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cstring>

#include "core/error.h"
#include "scene/ggx_energy.h"

namespace ot {
namespace {

// Brute force over more primitives than this is unrolled (trace_brute.glsl): 2048 x 18
// rays per path stays inside llvmpipe's loop budget with the plain loop, which is faster there.
constexpr std::uint32_t kBruteUnrollFrom = 2048;

}  // namespace

void SceneBuffers::upload_geometry(const GpuScene& scene) {
  triangles_ = gpu::Buffer("triangle", scene.triangles, gl_);
  normals_ = gpu::Buffer("vertex-normal", scene.normals, gl_);
  spheres_ = gpu::Buffer("sphere", scene.spheres, gl_);
  materials_ = gpu::Buffer("material", scene.materials, gl_);
  lights_ = gpu::Buffer("light", scene.lights, gl_);
  bool sphere_free = allow_specialize_ && scene.spheres.empty();
  if ((scene.prim_count() > kBruteUnrollFrom) != (prims_ > kBruteUnrollFrom) || sphere_free != sphere_free_)
    programs_.clear();
  upload_materials(scene);
  prims_ = scene.prim_count();
  sphere_free_ = sphere_free;
  make_texel_views();
  gpu::check_gl("scene upload");
}

void SceneBuffers::upload_accel(const Accel& accel) {
  if (accel.kind == AccelKind::Octree)
    nodes_ = gpu::Buffer("octree-node", accel.octree_nodes, gl_);
  else if (accel.kind == AccelKind::Bvh)
    nodes_ = gpu::Buffer("BVH-node", accel.bvh_nodes, gl_);
  else
    nodes_ = gpu::Buffer("empty-node", 0, nullptr, gl_);
  indices_ = gpu::Buffer("primitive-index", accel.prim_indices, gl_);
  // A traversal keeps at most one node per level: height + 1 words (the kernels' shift
  // registers cost a select per word and step, so they are sized to the tree).
  std::uint32_t stack = std::max<std::uint32_t>(accel.stats.height + 1, 2);
  std::uint32_t words = accel.kind == AccelKind::Octree ? OT_OCTREE_STACK_WORDS : OT_BVH_STACK_WORDS;
  if (accel.kind != AccelKind::None && stack > words)
    throw Error(
        fmt::format("the accelerator's height {} exceeds the kernels' stack of {} words", accel.stats.height, words));
  // An octree whose root is a leaf tests every primitive, as brute force does: specialised
  // kernels then run brute force's loop and leave out the walk, whose code alone slows
  // llvmpipe (smallpt's 15 primitives path-trace in 0.74 of the time).
  const bool one_leaf = allow_specialize_ && accel.kind == AccelKind::Octree && accel.octree_nodes.size() == 1;
  const AccelKind traversal = one_leaf ? AccelKind::None : accel.kind;
  if (traversal != traversal_ || stack != stack_ || accel.root_list != root_list_) programs_.clear();
  traversal_ = traversal;
  stack_ = stack;
  root_list_ = accel.root_list;
  make_texel_views();
  gpu::check_gl("accelerator upload");
}

// The PBR and environment buffers, where the scene has them (else none: the kernels
// without OT_PBR / OT_ENVIRONMENT do not declare them).
void SceneBuffers::upload_materials(const GpuScene& scene) {
  const bool environment = scene.environment != nullptr;
  if (scene.has_pbr() != pbr_ || scene.alpha != alpha_ || environment != environment_) programs_.clear();
  pbr_ = scene.has_pbr();
  alpha_ = scene.alpha;
  environment_ = environment;
  if (pbr_) {
    pbr_materials_ = gpu::Buffer("PBR-material", scene.pbr, gl_);
    attributes_ = gpu::Buffer("vertex-attribute", scene.attributes, gl_);
    texels_ = gpu::Buffer("texture-texel", scene.textures.texels, gl_);
    texture_descs_ = gpu::Buffer("texture", scene.textures.textures, gl_);
    const auto table = ggx_energy_table();
    ggx_energy_ = gpu::Buffer("GGX-energy", table.size() * sizeof(float), table.data(), gl_);
  } else {
    for (gpu::Buffer* b : {&pbr_materials_, &attributes_, &texels_, &texture_descs_, &ggx_energy_}) *b = gpu::Buffer();
  }
  if (!environment_) environment_map_ = gpu::Buffer();
  upload_environment(scene);
}

void SceneBuffers::upload_materials_only(const GpuScene& scene) {
  materials_ = gpu::Buffer("material", scene.materials, gl_);
  lights_ = gpu::Buffer("light", scene.lights, gl_);
  if (pbr_) pbr_materials_ = gpu::Buffer("PBR-material", scene.pbr, gl_);
  if (scene.alpha != alpha_) programs_.clear();
  alpha_ = scene.alpha;
  gpu::check_gl("material upload");
}

void SceneBuffers::upload_environment(const GpuScene& scene) {
  if (!scene.environment) return;
  const EnvironmentMap& env = *scene.environment;
  std::vector<std::uint8_t> bytes(env.bytes());
  std::memcpy(bytes.data(), &env.params, sizeof(env.params));
  std::memcpy(bytes.data() + sizeof(env.params), env.data.data(), env.data.size() * sizeof(float));
  environment_map_ = gpu::Buffer("environment", bytes, gl_);
  gpu::check_gl("environment upload");
}

// Views of the current buffers (octree nodes are 4 words, BVH nodes 8), and whether the
// kernels read through them: only where no view would be clamped by the driver's limit.
void SceneBuffers::make_texel_views() {
  triangle_texels_ = gpu::TexelView(triangles_, GL_RGBA32UI);
  index_texels_ = gpu::TexelView(indices_, GL_R32UI);
  node_texels_ = gpu::TexelView(nodes_, GL_RGBA32UI);
  auto fits = [&](const gpu::TexelView& v) { return v.texels() <= std::uint64_t(gl_.max_texture_buffer_texels); };
  bool texel_fetch = allow_texel_fetch_ && fits(triangle_texels_) && fits(index_texels_) && fits(node_texels_);
  if (texel_fetch != texel_fetch_) programs_.clear();
  texel_fetch_ = texel_fetch;
}

void SceneBuffers::upload_params(const gpu::FrameParams& params) {
  if (params_.id() == 0)
    params_ = gpu::Buffer("parameter", sizeof(params), &params, gl_);
  else
    params_.upload(&params, sizeof(params));
}

void SceneBuffers::bind() const {
  params_.bind_uniform(OT_BINDING_PARAMS);
  triangles_.bind(OT_BINDING_TRIANGLES);
  normals_.bind(OT_BINDING_NORMALS);
  spheres_.bind(OT_BINDING_SPHERES);
  materials_.bind(OT_BINDING_MATERIALS);
  lights_.bind(OT_BINDING_LIGHTS);
  nodes_.bind(OT_BINDING_NODES);
  indices_.bind(OT_BINDING_INDICES);
  if (pbr_) {
    pbr_materials_.bind(OT_BINDING_PBR);
    attributes_.bind(OT_BINDING_ATTRIBUTES);
    texels_.bind(OT_BINDING_TEXELS);
    texture_descs_.bind(OT_BINDING_TEXTURES);
    ggx_energy_.bind_uniform(OT_UBO_GGX_ENERGY);
  }
  if (environment_) environment_map_.bind(OT_BINDING_ENVIRONMENT);
  if (texel_fetch_) {
    triangle_texels_.bind(OT_UNIT_TRIANGLES);
    index_texels_.bind(OT_UNIT_INDICES);
    node_texels_.bind(OT_UNIT_NODES);
  }
}

const gpu::Program& SceneBuffers::program(const std::string& file) {
  auto it = programs_.find(file);
  if (it != programs_.end()) return it->second;
  gpu::Defines defines;
  if (texel_fetch_) defines.emplace_back("OT_TEXEL_FETCH", "1");
  if (sphere_free_) defines.emplace_back("OT_NO_SPHERES", "1");
  if (pbr_) defines.emplace_back("OT_PBR", "1");
  if (alpha_) defines.emplace_back("OT_ALPHA", "1");
  if (environment_) defines.emplace_back("OT_ENVIRONMENT", "1");
  if (sampler_ == SamplerKind::Independent) defines.emplace_back("OT_SAMPLER_INDEPENDENT", "1");
  if (traversal_ == AccelKind::Octree) {
    defines.emplace_back("OT_ACCEL_OCTREE", "1");
    defines.emplace_back("OT_OCTREE_STACK", std::to_string(stack_));
    // The root list's ids as constants: its tests then read the same triangles at
    // addresses known when compiling (on llvmpipe, the octree path-traces the deer 13 %
    // faster than with the ids read from the parameter block).
    if (allow_specialize_ && !root_list_.empty())
      defines.emplace_back("OT_ROOT_LIST", fmt::format("{}u", fmt::join(root_list_, "u, ")));
  } else if (traversal_ == AccelKind::Bvh) {
    defines.emplace_back("OT_ACCEL_BVH", "1");
    defines.emplace_back("OT_BVH_STACK", std::to_string(stack_));
  } else {
    defines.emplace_back("OT_ACCEL_NONE", "1");
    if (prims_ > kBruteUnrollFrom) defines.emplace_back("OT_BRUTE_UNROLL", "1");
  }
  return programs_.emplace(file, gpu::Program(file, defines)).first->second;
}

void SceneBuffers::set_sampler(SamplerKind kind) {
  if (kind != sampler_) programs_.clear();
  sampler_ = kind;
}

std::uint64_t SceneBuffers::bytes() const {
  return params_.bytes() + triangles_.bytes() + normals_.bytes() + spheres_.bytes() + materials_.bytes() +
         lights_.bytes() + nodes_.bytes() + indices_.bytes() + pbr_materials_.bytes() + attributes_.bytes() +
         texels_.bytes() + texture_descs_.bytes() + ggx_energy_.bytes() + environment_map_.bytes();
}

}  // namespace ot
