// Texture lookups without bindless textures or samplers (GL 4.3): every texture and mip
// level lives in one buffer of RGBA8 (or RGBA16F) texels, described by TextureDesc
// (layout.h); filtering is done here. Shared by GLSL and the C++ tests; reads `texels[]`
// (uint) and `textures[]` (TextureDesc), which GLSL declares in texture_buffers.glsl and
// the C++ mirror holds as members (material_kernels.h).
// - uv as glTF defines it: (0, 0) is the image's top-left corner, v grows downwards; texel
//   (x, y) covers [x, x + 1) / width by [y, y + 1) / height; texel centres are at + 0.5.
// - wrap modes per axis: repeat, clamp to edge, mirrored repeat (OT_WRAP_*).
// - sRGB textures (OT_TEXTURE_SRGB: base colour, emission) are decoded to linear per texel,
//   before any filtering; other RGBA8 ones (metallic-roughness: G roughness, B metallic;
//   normals) are returned as stored, in [0, 1]; RGBA16F ones (OT_TEXTURE_HALF: EXR and
//   Radiance HDR images) are linear, as stored.
// - tex_sample(ref, uv, lod): KHR_texture_transform applied to uv, then trilinear
//   filtering between the two mip levels around the explicit lod (0: full resolution;
//   clamped to the chain), each level bilinear.

// KHR_texture_transform: uv' = offset + R (scale * uv), R = [cos sin; -sin cos].
vec2 tex_transform_uv(vec2 uv, vec2 offset, float rotation, vec2 scale) {
  vec2 s = scale * uv;
  float c = cos(rotation);
  float r = sin(rotation);
  return offset + vec2(c * s.x + r * s.y, -r * s.x + c * s.y);
}

float srgb_to_linear(float c) { return c <= 0.04045f ? c / 12.92f : pow((c + 0.055f) / 1.055f, 2.4f); }

uvec2 tex_level_size(TextureDesc t, uint level) { return uvec2(max(t.width >> level, 1u), max(t.height >> level, 1u)); }

// 32-bit words per texel: 1 (RGBA8) or 2 (RGBA16F).
uint tex_words(TextureDesc t) { return (t.flags & OT_TEXTURE_HALF) != 0u ? 2u : 1u; }

uint tex_level_offset(TextureDesc t, uint level) {
  uint offset = t.offset;
  for (uint l = 0u; l < level; ++l) {
    uvec2 s = tex_level_size(t, l);
    offset += s.x * s.y * tex_words(t);
  }
  return offset;
}

// A texel index i >= -n on an axis of n texels, wrapped (GLSL's % is undefined for
// negative operands: i is moved up by a whole period first).
int tex_wrap(int i, int n, uint mode) {
  if (mode == OT_WRAP_CLAMP) return clamp(i, 0, n - 1);
  if (mode == OT_WRAP_MIRROR) {
    int k = (i + 2 * n) % (2 * n);
    return k < n ? k : 2 * n - 1 - k;
  }
  return (i + n) % n;
}

// One texel, linear (sRGB decoded).
vec4 tex_fetch(TextureDesc t, uint offset, uvec2 size, ivec2 p) {
  uint x = uint(tex_wrap(p.x, int(size.x), t.wrap_s));
  uint y = uint(tex_wrap(p.y, int(size.y), t.wrap_t));
  uint i = y * size.x + x;
  if ((t.flags & OT_TEXTURE_HALF) != 0u) {
    uint at = offset + 2u * i;
    return vec4(unpackHalf2x16(texels[at]), unpackHalf2x16(texels[at + 1u]));
  }
  vec4 c = unpackUnorm4x8(texels[offset + i]);
  if ((t.flags & OT_TEXTURE_SRGB) != 0u) c = vec4(srgb_to_linear(c.x), srgb_to_linear(c.y), srgb_to_linear(c.z), c.w);
  return c;
}

// A coordinate brought into one period of its wrap mode (2 for mirror), or near [0, 1] for
// clamp, so that texel indices stay small; NaN becomes 0.
float tex_reduce(float u, uint mode) {
  if (!(abs(u) < 1e30f)) return 0.0f;
  if (mode == OT_WRAP_CLAMP) return clamp(u, -1.0f, 2.0f);
  float period = mode == OT_WRAP_MIRROR ? 2.0f : 1.0f;
  return u - period * floor(u / period);
}

vec4 tex_bilinear(TextureDesc t, uint level, vec2 uv) {
  uvec2 size = tex_level_size(t, level);
  uint offset = tex_level_offset(t, level);
  vec2 x = vec2(tex_reduce(uv.x, t.wrap_s), tex_reduce(uv.y, t.wrap_t)) * vec2(size) - vec2(0.5f);
  vec2 x0 = floor(x);
  vec2 f = x - x0;
  ivec2 p = ivec2(x0);
  vec4 a = mix(tex_fetch(t, offset, size, p), tex_fetch(t, offset, size, p + ivec2(1, 0)), f.x);
  vec4 b = mix(tex_fetch(t, offset, size, p + ivec2(0, 1)), tex_fetch(t, offset, size, p + ivec2(1, 1)), f.x);
  return mix(a, b, f.y);
}

// Trilinear lookup of texture `index` at uv (already transformed) and level of detail lod.
vec4 tex_sample_lod(uint index, vec2 uv, float lod) {
  TextureDesc t = textures[index];
  float l = clamp(lod, 0.0f, float(t.levels - 1u));
  uint l0 = uint(floor(l));
  uint l1 = min(l0 + 1u, t.levels - 1u);
  vec4 c0 = tex_bilinear(t, l0, uv);
  float f = l - float(l0);
  return f > 0.0f ? mix(c0, tex_bilinear(t, l1, uv), f) : c0;
}

// A material's texture (TextureRef) at uv with its transform; `fallback` without one.
vec4 tex_sample(TextureRef ref, vec2 uv, float lod, vec4 fallback) {
  if (ref.texture == OT_NO_TEXTURE) return fallback;
  return tex_sample_lod(ref.texture, tex_transform_uv(uv, ref.uv_offset, ref.rotation, ref.uv_scale), lod);
}
