// pbr_material.glsl through its C++ compilation: factors times textures (sRGB base colour
// and emission, metallic-roughness G and B), times the vertex colour; TEXCOORD_1 when a
// texture asks for it; tangent-space normal maps with the bitangent sign; the alpha modes.
#include <gtest/gtest.h>

#include "image/texture.h"
#include "scene/material_kernels.h"

namespace ot {
namespace {

using glsl::vec2;
using glsl::vec3;
using glsl::vec4;
using u8 = std::uint8_t;

const gpu::TextureRef kNone{OT_NO_TEXTURE, 0.0f, vec2(0.0f), vec2(1.0f), 0u, 0u};

gpu::TextureRef ref(std::uint32_t texture, std::uint32_t texcoord = 0) {
  return {texture, 0.0f, vec2(0.0f), vec2(1.0f), texcoord, 0u};
}

gpu::PbrMaterial factors() {
  gpu::PbrMaterial m{};
  m.base_color = vec4(0.5f, 0.25f, 1.0f, 0.8f);
  m.emission = vec3(2.0f, 0.0f, 1.0f);
  m.metallic = 0.5f;
  m.roughness = 0.8f;
  m.ior = 1.5f;
  m.normal_scale = 1.0f;
  m.alpha_cutoff = 0.5f;
  m.base_color_texture = m.metallic_roughness_texture = m.normal_texture = m.emission_texture =
      m.clearcoat_normal_texture = m.clearcoat_texture = m.clearcoat_roughness_texture = kNone;
  return m;
}

// One-texel textures, so any uv reads that texel.
TextureImage texel(u8 r, u8 g, u8 b, u8 a, bool srgb) {
  TextureImage t;
  t.name = "texel";
  t.width = t.height = 1;
  t.rgba = {r, g, b, a};
  t.srgb = srgb;
  return t;
}

struct Surfaces {
  TexturePack pack;
  glsl::SurfaceKernel k;
  explicit Surfaces(const std::vector<TextureImage>& images) : pack(pack_textures(images)) {
    k.texels = pack.texels;
    k.textures = pack.textures;
  }
  glsl::SurfaceKernel::PbrSurface at(const gpu::PbrMaterial& m, vec4 uv = vec4(0.3f, 0.6f, 0.7f, 0.2f),
                                     vec4 color = vec4(1.0f), vec4 tangent = vec4(1, 0, 0, 1)) {
    return k.pbr_surface(m, uv, color, vec3(0, 0, 1), tangent, -100.0f);  // level 0
  }
};

TEST(PbrMaterial, FactorsAloneAndTheAlphaModes) {
  Surfaces s({texel(0, 0, 0, 0, false)});
  gpu::PbrMaterial m = factors();
  auto p = s.at(m, vec4(0.5f), vec4(1.0f, 0.5f, 1.0f, 1.0f));
  EXPECT_EQ(p.params.base_color, vec3(0.5f, 0.125f, 1.0f));  // times the vertex colour
  EXPECT_EQ(p.params.metallic, 0.5f);
  EXPECT_EQ(p.params.roughness, 0.8f);
  EXPECT_EQ(p.emission, vec3(2.0f, 0.0f, 1.0f));
  EXPECT_EQ(p.normal, vec3(0, 0, 1));
  EXPECT_EQ(p.alpha, 1.0f);  // opaque
  m.flags = OT_ALPHA_BLEND;
  EXPECT_FLOAT_EQ(s.at(m).alpha, 0.8f);
  m.flags = OT_ALPHA_MASK;
  EXPECT_EQ(s.at(m).alpha, 1.0f);
  m.alpha_cutoff = 0.9f;
  EXPECT_EQ(s.at(m).alpha, 0.0f);
  EXPECT_TRUE(s.k.pbr_passes_through(0.0f, 0.0f));
  EXPECT_FALSE(s.k.pbr_passes_through(1.0f, 0.99f));
  EXPECT_TRUE(s.k.pbr_passes_through(0.3f, 0.5f));
}

TEST(PbrMaterial, TexturesMultiplyTheirFactors) {
  // 0: sRGB base colour (128, 255, 0, alpha 128); 1: metallic-roughness (G 128, B 255);
  // 2: sRGB emission (255, 0, 128).
  Surfaces s({texel(128, 255, 0, 128, true), texel(0, 128, 255, 255, false), texel(255, 0, 128, 255, true)});
  gpu::PbrMaterial m = factors();
  m.base_color_texture = ref(0);
  m.metallic_roughness_texture = ref(1);
  m.emission_texture = ref(2);
  m.flags = OT_ALPHA_BLEND;
  auto p = s.at(m);
  EXPECT_NEAR(p.params.base_color.x, 0.5f * 0.21586f, 1e-5f);
  EXPECT_NEAR(p.params.base_color.y, 0.25f, 1e-6f);
  EXPECT_EQ(p.params.base_color.z, 0.0f);
  EXPECT_NEAR(p.alpha, 0.8f * 128.0f / 255.0f, 1e-6f);  // alpha is linear
  EXPECT_NEAR(p.params.roughness, 0.8f * 128.0f / 255.0f, 1e-6f);
  EXPECT_NEAR(p.params.metallic, 0.5f, 1e-6f);
  EXPECT_NEAR(p.emission.x, 2.0f, 1e-6f);
  EXPECT_NEAR(p.emission.z, 0.21586f, 1e-5f);
}

TEST(PbrMaterial, TexcoordOnePicksTheSecondUvSet) {
  // A 2 x 1 texture: left texel black, right white; TEXCOORD_0 points left, TEXCOORD_1 right.
  TextureImage t = texel(0, 0, 0, 255, false);
  t.width = 2;
  t.rgba = {0, 0, 0, 255, 255, 255, 255, 255};
  t.wrap_s = t.wrap_t = OT_WRAP_CLAMP;
  Surfaces s({t});
  gpu::PbrMaterial m = factors();
  m.base_color = vec4(1.0f);
  m.base_color_texture = ref(0, 0);
  const vec4 uv(0.1f, 0.5f, 0.9f, 0.5f);
  EXPECT_EQ(s.at(m, uv).params.base_color.x, 0.0f);
  m.base_color_texture = ref(0, 1);
  EXPECT_EQ(s.at(m, uv).params.base_color.x, 1.0f);
}

TEST(PbrMaterial, NormalMapsFollowTheTangentFrame) {
  // 0: flat (128, 128, 255); 1: towards +t (255, 128, 128); 2: towards +b (128, 255, 128).
  Surfaces s({texel(128, 128, 255, 255, false), texel(255, 128, 128, 255, false), texel(128, 255, 128, 255, false)});
  gpu::PbrMaterial m = factors();
  const auto normal = [&](std::uint32_t tex, vec4 tangent, float scale = 1.0f) {
    m.normal_texture = ref(tex);
    m.normal_scale = scale;
    return s.at(m, vec4(0.5f), vec4(1.0f), tangent).normal;
  };
  EXPECT_GT(normal(0, vec4(1, 0, 0, 1)).z, 0.9999f);
  EXPECT_GT(glm::dot(normal(1, vec4(1, 0, 0, 1)), vec3(1, 0, 0)), 0.99f);
  EXPECT_GT(glm::dot(normal(1, vec4(0, 2, 0.5f, 1)), vec3(0, 1, 0)), 0.99f);  // tangent made unit, orthogonal
  // The bitangent is cross(n, t) w: +y for w = 1, -y for w = -1.
  EXPECT_GT(glm::dot(normal(2, vec4(1, 0, 0, 1)), vec3(0, 1, 0)), 0.99f);
  EXPECT_GT(glm::dot(normal(2, vec4(1, 0, 0, -1)), vec3(0, -1, 0)), 0.99f);
  // normal_scale scales the map's x and y; no tangent at all still gives a unit normal.
  EXPECT_NEAR(normal(1, vec4(1, 0, 0, 1), 0.0f).z, 1.0f, 1e-5f);
  EXPECT_NEAR(glm::length(normal(1, vec4(0.0f))), 1.0f, 1e-5f);
  // The clear coat has its own map; without it the coat keeps the unmapped normal.
  m.normal_texture = ref(1);
  EXPECT_EQ(s.at(m).params.clearcoat_normal, vec3(0, 0, 1));
  m.clearcoat_normal_texture = ref(2);
  EXPECT_GT(s.at(m).params.clearcoat_normal.y, 0.99f);
}

// KHR_materials_clearcoat: clearcoatTexture's R scales clearcoatFactor, and
// clearcoatRoughnessTexture's G scales clearcoatRoughnessFactor (linear values).
TEST(PbrMaterial, ClearcoatTexturesScaleTheirFactors) {
  Surfaces s({texel(51, 204, 0, 255, false), texel(204, 102, 0, 255, false)});
  gpu::PbrMaterial m = factors();
  m.clearcoat = 0.8f;
  m.clearcoat_roughness = 0.5f;
  EXPECT_FLOAT_EQ(s.at(m).params.clearcoat, 0.8f);
  EXPECT_FLOAT_EQ(s.at(m).params.clearcoat_roughness, 0.5f);
  m.clearcoat_texture = ref(0);  // R 0.2: the coat's factor, G ignored
  EXPECT_NEAR(s.at(m).params.clearcoat, 0.8f * 0.2f, 1e-5f);
  EXPECT_FLOAT_EQ(s.at(m).params.clearcoat_roughness, 0.5f);
  m.clearcoat_roughness_texture = ref(1);  // G 0.4: the coat's roughness, R ignored
  EXPECT_NEAR(s.at(m).params.clearcoat, 0.8f * 0.2f, 1e-5f);
  EXPECT_NEAR(s.at(m).params.clearcoat_roughness, 0.5f * 0.4f, 1e-5f);
}

// valid_reflection_normal against the condition it promises, on normals tilted every way
// about random facets and views: unit, in the plane of ng and n, the view's mirror image at
// a cosine of at least min(0.9 ng.v, 0.01) above the facet, turned no further than needed
// (a little less turn breaks the condition), and n itself where that already holds.
TEST(PbrMaterial, ValidReflectionNormalKeepsTheMirrorImageAboveTheSurface) {
  glsl::SurfaceKernel k;
  std::uint32_t state = 12345u;
  const auto u = [&] {
    state = state * 747796405u + 2891336453u;
    return float(state >> 8) / 16777216.0f;
  };
  const auto unit = [&] {
    vec3 p;
    do p = vec3(2 * u() - 1, 2 * u() - 1, 2 * u() - 1);
    while (glm::dot(p, p) > 1.0f || glm::dot(p, p) < 1e-4f);
    return glm::normalize(p);
  };
  const auto reflected_cos = [](vec3 ng, vec3 v, vec3 n) { return glm::dot(ng, 2.0f * glm::dot(n, v) * n - v); };
  int turned = 0;
  for (int i = 0; i < 20000; ++i) {
    const vec3 ng = unit();
    vec3 v = unit();
    if (glm::dot(v, ng) < 0.0f) v = -v;
    vec3 n = unit();
    if (glm::dot(n, ng) < 0.05f) n = glm::normalize(n + (0.05f - glm::dot(n, ng)) * ng);
    const float t = std::min(0.9f * glm::dot(ng, v), 0.01f);
    const vec3 m = k.valid_reflection_normal(ng, v, n);
    ASSERT_NEAR(glm::length(m), 1.0f, 1e-4f) << i;
    ASSERT_GE(reflected_cos(ng, v, m), t - 2e-4f) << i;
    if (reflected_cos(ng, v, n) >= t) {
      ASSERT_EQ(m, n) << i;
      continue;
    }
    ++turned;
    const vec3 axis = glm::normalize(glm::cross(ng, n));
    ASSERT_NEAR(glm::dot(m, axis), 0.0f, 1e-4f) << i;          // in the plane of ng and n
    ASSERT_GE(glm::dot(m, ng), glm::dot(n, ng) - 1e-5f) << i;  // toward ng, not past it
    const vec3 less = glm::normalize(m + 0.02f * (n - m));     // a little less turn
    if (glm::length(n - m) > 1e-3f) {
      ASSERT_LT(reflected_cos(ng, v, less), t + 1e-3f) << i;
    }
  }
  EXPECT_GT(turned, 2000);  // the case it is for is common among random tilts
}

}  // namespace
}  // namespace ot
