// GLSL only: the storage buffers texture.glsl reads (layout.h's TextureDesc and the packed
// texel words). The C++ mirror (material_kernels.h) holds the same names as members.
layout(std430, binding = OT_BINDING_TEXELS) readonly buffer TexelBuffer { uint texels[]; };
layout(std430, binding = OT_BINDING_TEXTURES) readonly buffer TextureBuffer { TextureDesc textures[]; };
