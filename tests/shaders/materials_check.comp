#version 430
#extension GL_GOOGLE_include_directive : enable
// The shared material, environment and texture files, which no product program includes
// yet, as one compute shader: glslangValidator checks it (tests/validate_shaders.sh, with
// -I src/shaders), and tests/materials_gpu_test.cpp runs it on the driver and compares
// every output with the C++ compilation of the same files. Invocation i reads three vec4
// of check_in and writes seven of check_out (see main).

layout(local_size_x = 64) in;

#include "prelude.glsl"
#include "layout.h"
#include "sampling.glsl"
#include "bsdf.glsl"
#include "microfacet.glsl"
#include "pbr_buffers.glsl"
#include "pbr.glsl"
#include "environment_buffer.glsl"
#include "environment.glsl"
#include "texture_buffers.glsl"
#include "texture.glsl"
#include "pbr_material.glsl"

layout(std430, binding = 0) readonly buffer CheckIn { vec4 check_in[]; };
layout(std430, binding = 1) writeonly buffer CheckOut { vec4 check_out[]; };

// in: (wo, roughness), (u, metallic), (wi, transmission); the rest of the material fixed.
PbrParams check_material(vec4 a, vec4 b, vec4 c) {
  return PbrParams(vec3(0.8f, 0.6f, 0.4f), b.w, a.w, 1.5f, c.w, 0.5f, 0.3f, normalize(vec3(0.1f, 0.0f, 1.0f)));
}

void main() {
  uint i = gl_GlobalInvocationID.x;
  vec4 a = check_in[3u * i];
  vec4 b = check_in[3u * i + 1u];
  vec4 c = check_in[3u * i + 2u];
  PbrParams m = check_material(a, b, c);
  vec3 n = vec3(0.0f, 0.0f, 1.0f);
  BsdfSample s = pbr_sample(m, n, a.xyz, b.xyz);
  check_out[7u * i] = vec4(s.weight, s.pdf);
  check_out[7u * i + 1u] = vec4(s.wi, s.specular ? 1.0f : 0.0f);
  check_out[7u * i + 2u] = vec4(pbr_eval(m, n, a.xyz, c.xyz), pbr_pdf(m, n, a.xyz, c.xyz));
  EnvSample e = env_sample(b.xy);
  check_out[7u * i + 3u] = vec4(e.dir, e.pdf);
  check_out[7u * i + 4u] = vec4(env_eval(c.xyz).xy, env_pdf(c.xyz), e.radiance.z);
  TextureRef ref = TextureRef(i % 3u, 0.4f, vec2(0.1f, -0.2f), vec2(1.5f, 0.75f), 0u, 0u);
  check_out[7u * i + 5u] = tex_sample(ref, 3.0f * b.xy - vec2(1.0f), 3.0f * b.z, vec4(0.0f));
  TextureRef none = TextureRef(OT_NO_TEXTURE, 0.0f, vec2(0.0f), vec2(1.0f), 0u, 0u);
  TextureRef map = TextureRef(1u, 0.0f, vec2(0.0f), vec2(1.0f), 1u, 0u);
  PbrMaterial pm = PbrMaterial(vec4(1.0f), ref, vec3(0.0f), 1.0f, none, 0.7f, 1.5f, 0.0f, 0.0f, map, 0.0f, 0.8f, 0.5f,
                               OT_ALPHA_MASK, map, none, none, none);
  PbrSurface ps = pbr_surface(pm, vec4(b.xy, c.xy), vec4(1.0f), n, vec4(a.xyz, c.w - 0.5f), b.z);
  check_out[7u * i + 6u] = vec4(ps.normal, ps.params.roughness + ps.params.base_color.x + ps.alpha);
}
