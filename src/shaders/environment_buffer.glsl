// GLSL only: the storage buffer environment.glsl reads (layout.h's EnvironmentParams, then
// the radiance and CDF floats). The C++ mirror (material_kernels.h) holds the same names
// as members instead.
layout(std430, binding = OT_BINDING_ENVIRONMENT) readonly buffer EnvironmentBuffer {
  EnvironmentParams env;
  float env_data[];
};
