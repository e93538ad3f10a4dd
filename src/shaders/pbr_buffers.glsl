// GLSL only: the GGX energy table pbr.glsl reads (scene/ggx_energy.h's floats; layout:
// OT_GGX_ENERGY_N in layout.h), as a uniform block of vec4 (std140 packs a vec4 array
// tightly, so the table's floats upload as they are). The C++ mirror (material_kernels.h)
// holds the table as a member and defines the same ggx_energy_at.
layout(std140, binding = OT_UBO_GGX_ENERGY) uniform GgxEnergyBlock {
  vec4 ggx_energy4[2 * OT_GGX_ENERGY_E5 / 4];
};

float ggx_energy_at(uint i) { return ggx_energy4[i >> 2u][i & 3u]; }
