// GLSL only: the storage buffer pbr.glsl reads, the GGX energy table of scene/ggx_energy.h
// (layout: OT_GGX_ENERGY_N in layout.h). The C++ mirror (material_kernels.h) holds it as a
// member instead.
layout(std430, binding = OT_BINDING_GGX_ENERGY) readonly buffer GgxEnergyBuffer { float ggx_energy[]; };
