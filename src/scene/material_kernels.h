// The CPU mirror of the material, environment and texture shader files: they compile as
// C++ inside these structs (as kernels.h does for the path tracer's files), so the tests
// run the very code the GPU runs.
#pragma once
#include <span>

#include "scene/ggx_energy.h"
#include "shaders/kernels.h"

// The includes below are code, in the order the shaders include them: clang-format keeps out.
// clang-format off
namespace ot::glsl {

// GGX alone (pure functions).
struct MicrofacetFunctions : Functions {
#include "shaders/microfacet.glsl"
};

// The glTF metallic-roughness BSDF, over the GGX energy table (pbr_buffers.glsl in GLSL).
struct MaterialFunctions : MicrofacetFunctions {
  std::span<const float> ggx_energy = ot::ggx_energy_table();
  float ggx_energy_at(uint i) const { return ggx_energy[i]; }
#include "shaders/pbr.glsl"
};

// The environment light over its buffer (environment_buffer.glsl in GLSL).
struct EnvironmentKernel : Functions {
  EnvironmentParams env{};
  std::span<const float> env_data;
#include "shaders/environment.glsl"
};

// Texture lookups over the packed texels (texture_buffers.glsl in GLSL).
struct TextureKernel : Functions {
  std::span<const uint> texels;
  std::span<const TextureDesc> textures;
#include "shaders/texture.glsl"
};

// A glTF material at a surface point: textures, normal maps, alpha (pbr_material.glsl).
struct SurfaceKernel : MaterialFunctions {
  std::span<const uint> texels;
  std::span<const TextureDesc> textures;
#include "shaders/texture.glsl"
#include "shaders/pbr_material.glsl"
};

}  // namespace ot::glsl
// clang-format on
