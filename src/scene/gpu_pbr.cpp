// The PBR part of GpuScene: layout.h's PbrMaterial per material (from PbrDesc), the
// triangles' vertex attributes (uv, tangents, colours) and the packed textures. Built only
// for scenes with a PBR material, so that the thesis's scenes upload what they always did.
// A quad's image stands upright on it: its top-left corner at origin + edge_v, its top
// right at origin + edge_u + edge_v (uv (a, 1 - b) at origin + a edge_u + b edge_v), with
// tangent edge_u; the bitangent cross(n, t) w then points up the image (glTF's +Y).
#include <glm/gtc/packing.hpp>

#include "scene/gpu_scene.h"
#include "shaders/kernels.h"

namespace ot {
namespace {

gpu::TextureRef texture_ref(const TextureSlot& t, std::size_t images) {
  const bool present = t.present() && static_cast<std::size_t>(t.image) < images;
  return {present ? static_cast<std::uint32_t>(t.image) : OT_NO_TEXTURE, t.rotation, t.offset, t.scale, t.texcoord, 0u};
}

gpu::PbrMaterial convert_pbr(const PbrDesc& d, std::size_t images) {
  gpu::PbrMaterial m{};
  m.base_color = d.base_color;
  m.base_color_texture = texture_ref(d.base_color_texture, images);
  m.emission = d.emission;
  m.metallic = d.metallic;
  m.emission_texture = texture_ref(d.emission_texture, images);
  m.roughness = d.roughness;
  m.ior = d.ior;
  m.transmission = d.transmission;
  m.clearcoat = d.clearcoat;
  m.metallic_roughness_texture = texture_ref(d.metallic_roughness_texture, images);
  m.clearcoat_roughness = d.clearcoat_roughness;
  m.normal_scale = d.normal_scale;
  m.alpha_cutoff = d.alpha_cutoff;
  m.flags = (d.alpha_mode & OT_PBR_ALPHA_MODE_MASK) | (d.double_sided ? OT_PBR_DOUBLE_SIDED : 0u);
  m.normal_texture = texture_ref(d.normal_texture, images);
  m.clearcoat_normal_texture = texture_ref(d.clearcoat_normal_texture, images);
  m.clearcoat_texture = texture_ref(d.clearcoat_texture, images);
  m.clearcoat_roughness_texture = texture_ref(d.clearcoat_roughness_texture, images);
  return m;
}

// One corner's attributes before packing.
struct Corner {
  glm::vec4 uv{0.0f};
  glm::vec4 tangent{0.0f};  // w = 0: none
  glm::vec4 color{1.0f};
};

void pack(gpu::TriangleAttributes& a, const Corner (&c)[3], bool tangents, bool colors) {
  glsl::Functions f;
  a = {};
  a.uv_0 = c[0].uv;
  a.uv_1 = c[1].uv;
  a.uv_2 = c[2].uv;
  std::uint32_t* t[3] = {&a.tangent_0, &a.tangent_1, &a.tangent_2};
  for (int k = 0; k < 3; ++k) {
    vec3 v(c[k].tangent);
    float len = glm::length(v);
    const bool ok = tangents && std::isfinite(len) && len > 1e-12f;
    *t[k] = ok ? f.oct_encode(v / len) : 0u;
    if (c[k].tangent.w < 0.0f) a.flags |= 1u << k;
    tangents = ok && tangents;
  }
  if (tangents) a.flags |= OT_ATTR_TANGENTS;
  if (colors) {
    a.flags |= OT_ATTR_COLORS;
    auto half = [](glm::vec4 v) { return glm::uvec2(glm::packHalf2x16({v.x, v.y}), glm::packHalf2x16({v.z, v.w})); };
    a.color_01 = glm::uvec4(half(c[0].color), half(c[1].color));
    a.color_2 = half(c[2].color);
  }
}

void write_quad_attributes(GpuScene& gpu, const Object& o, std::uint32_t first) {
  const bool mirrored = o.mirrored();
  // The corners as write_world orders them: p0, pu, puv and p0, puv, pv (pu and pv swapped
  // when mirrored).
  glm::vec4 uv0(0, 1, 0, 1), uu(1, 1, 1, 1), uuv(1, 0, 1, 0), uvv(0, 0, 0, 0);
  if (mirrored) std::swap(uu, uvv);
  const vec3 t = vec3(o.transform.matrix() * glm::vec4(o.edge_u, 0.0f));
  const glm::vec4 tangent(t, mirrored ? -1.0f : 1.0f);
  Corner a[3] = {{uv0, tangent}, {uu, tangent}, {uuv, tangent}};
  Corner b[3] = {{uv0, tangent}, {uuv, tangent}, {uvv, tangent}};
  pack(gpu.attributes[first], a, true, false);
  pack(gpu.attributes[first + 1], b, true, false);
}

void write_mesh_attributes(GpuScene& gpu, const Object& o, std::uint32_t first) {
  const Mesh& mesh = *o.mesh;
  const bool mirrored = o.mirrored();
  const glm::mat3 m(o.transform.matrix());
  const bool tangents = !mesh.tangents.empty();
  const bool colors = !mesh.colors.empty();
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    Corner c[3];
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t v = mesh.faces[f][mesh_corner(mirrored, k)];
      if (!mesh.texcoords[0].empty()) c[k].uv = glm::vec4(mesh.texcoords[0][v], c[k].uv.z, c[k].uv.w);
      if (!mesh.texcoords[1].empty()) c[k].uv = glm::vec4(c[k].uv.x, c[k].uv.y, mesh.texcoords[1][v]);
      if (tangents) {
        const glm::vec4 t = mesh.tangents[v];
        c[k].tangent = glm::vec4(m * vec3(t), (t.w < 0.0f) != mirrored ? -1.0f : 1.0f);
      }
      if (colors) c[k].color = mesh.colors[v];
    }
    pack(gpu.attributes[first + f], c, tangents, colors);
  }
}

}  // namespace

void write_object_attributes(GpuScene& gpu, const Scene& scene, std::size_t object) {
  if (!gpu.has_pbr()) return;
  const Object& o = scene.objects[object];
  const std::uint32_t first = scene.first_triangle(object);
  if (o.kind == Object::Kind::Quad) write_quad_attributes(gpu, o, first);
  if (o.kind == Object::Kind::Mesh) write_mesh_attributes(gpu, o, first);
}

void convert_pbr_materials(GpuScene& gpu, const Scene& scene) {
  gpu.pbr.clear();
  gpu.alpha = false;
  for (const Material& m : scene.materials) {
    gpu.pbr.push_back(m.type == MaterialType::Pbr ? convert_pbr(m.pbr, scene.images.size()) : gpu::PbrMaterial{});
    if (m.type == MaterialType::Pbr && m.pbr.alpha_mode != OT_ALPHA_OPAQUE) gpu.alpha = true;
  }
}

void build_gpu_pbr(GpuScene& gpu, const Scene& scene, std::size_t max_texture_bytes) {
  bool any = false;
  for (const Material& m : scene.materials) any = any || m.type == MaterialType::Pbr;
  if (!any) return;
  convert_pbr_materials(gpu, scene);
  gpu.attributes.assign(gpu.triangles.size(), gpu::TriangleAttributes{});
  for (std::size_t i = 0; i < scene.objects.size(); ++i) write_object_attributes(gpu, scene, i);
  gpu.textures = pack_textures(scene.images, max_texture_bytes);
}

}  // namespace ot
