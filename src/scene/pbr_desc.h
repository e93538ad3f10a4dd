// PbrDesc: a glTF 2.0 metallic-roughness material as the CPU side holds it, from a scene
// file's "pbr" material or from a model's own materials, before it becomes layout.h's
// gpu::PbrMaterial. Defaults are glTF's. Textures are TextureSlots: an index into the
// owner's images (Mesh::images for a model's materials, Scene::images once in a scene),
// each image already decoded with its sRGB flag and wrap modes (image/texture.h), plus
// the KHR_texture_transform and TEXCOORD_n of its use.
#pragma once
#include <array>
#include <cstdint>

#include "core/math.h"
#include "shaders/layout.h"

namespace ot {

struct TextureSlot {
  std::int32_t image = -1;     // index into the owner's images; -1: no texture
  std::uint32_t texcoord = 0;  // TEXCOORD_0 or TEXCOORD_1
  glm::vec2 offset{0.0f};      // KHR_texture_transform: uv' = offset + R(rotation) (scale * uv)
  glm::vec2 scale{1.0f};
  float rotation = 0.0f;  // radians, counter-clockwise in uv space
  bool present() const { return image >= 0; }
};

struct PbrDesc {
  glm::vec4 base_color{1.0f};  // linear RGB and alpha
  float metallic = 1.0f;
  float roughness = 1.0f;
  float ior = 1.5f;
  float transmission = 0.0f;
  float clearcoat = 0.0f;
  float clearcoat_roughness = 0.0f;
  vec3 emission{0.0f};  // emissive factor x emission strength, linear
  float normal_scale = 1.0f;
  std::uint32_t alpha_mode = OT_ALPHA_OPAQUE;  // OT_ALPHA_*
  float alpha_cutoff = 0.5f;
  bool double_sided = false;
  TextureSlot base_color_texture;           // sRGB
  TextureSlot metallic_roughness_texture;   // linear: G roughness, B metallic
  TextureSlot normal_texture;               // linear, tangent space
  TextureSlot emission_texture;             // sRGB
  TextureSlot clearcoat_normal_texture;     // linear, tangent space
  TextureSlot clearcoat_texture;            // linear: R scales clearcoat
  TextureSlot clearcoat_roughness_texture;  // linear: G scales clearcoat_roughness

  // Every slot, in the order above.
  std::array<TextureSlot*, 7> slots() {
    return {&base_color_texture,         &metallic_roughness_texture, &normal_texture,
            &emission_texture,           &clearcoat_normal_texture,   &clearcoat_texture,
            &clearcoat_roughness_texture};
  }
  std::array<const TextureSlot*, 7> slots() const {
    return {&base_color_texture,         &metallic_roughness_texture, &normal_texture,
            &emission_texture,           &clearcoat_normal_texture,   &clearcoat_texture,
            &clearcoat_roughness_texture};
  }
};

}  // namespace ot
