#version 430
#extension GL_GOOGLE_include_directive : enable
// The shared material, environment and texture files, which no product program includes
// yet, compiled as one compute shader by glslangValidator (tests/validate_shaders.sh, with
// -I src/shaders): each function is called once, so the check covers their bodies and calls.

layout(local_size_x = 1) in;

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

layout(std430, binding = 0) buffer CheckOut { vec4 check_out[]; };

void main() {
  PbrParams m = PbrParams(vec3(0.8f), 0.5f, 0.3f, 1.5f, 0.5f, 1.0f, 0.2f, vec3(0.0f, 0.0f, 1.0f));
  vec3 n = vec3(0.0f, 0.0f, 1.0f);
  vec3 wo = normalize(vec3(0.3f, 0.1f, 1.0f));
  BsdfSample s = pbr_sample(m, n, wo, vec3(0.2f, 0.4f, 0.6f));
  check_out[0] = vec4(s.weight, s.pdf);
  check_out[1] = vec4(pbr_eval(m, n, wo, s.wi), pbr_pdf(m, n, wo, s.wi));
  check_out[2] = vec4(ggx_sample_vndf(wo, 0.1f, vec2(0.5f)), ggx_pdf_vndf(wo, n, 0.1f));
  EnvSample e = env_sample(vec2(0.3f, 0.7f));
  check_out[3] = vec4(e.radiance, e.pdf);
  check_out[4] = vec4(env_eval(wo), env_pdf(wo));
  TextureRef ref = TextureRef(0u, 0.5f, vec2(0.1f), vec2(2.0f), 0u, 0u);
  check_out[5] = tex_sample(ref, vec2(0.3f, 0.6f), 1.5f, vec4(1.0f));
}
