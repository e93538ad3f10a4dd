#version 430
// The path tracer: one sample per pixel of one tile per dispatch, added to the
// accumulation buffer (rgb sum, sample count). An iterative path loop with next-event
// estimation on diffuse surfaces, combined with BSDF sampling by multiple importance
// sampling (power heuristic), and Russian roulette. The accelerator is chosen at compile
// time: trace_closest / trace_any come from exactly one trace_*.glsl.

layout(local_size_x = 8, local_size_y = 8) in;

#include "prelude.glsl"
#include "layout.h"
#include "buffers.glsl"
#include "rng.glsl"
#include "sampler.glsl"
#include "sampling.glsl"
#include "normals.glsl"
#include "intersect.glsl"
#include "accel.glsl"
#include "camera.glsl"
#include "bsdf.glsl"
#include "surface.glsl"
#include "lights.glsl"

layout(std430, binding = OT_BINDING_ACCUM) buffer AccumBuffer { vec4 accum[]; };
layout(std430, binding = OT_BINDING_IDS) buffer IdBuffer { uint ids[]; };

uniform uvec2 u_tile_origin;
uniform uint u_sample_index;
// Adaptive sampling (OT_ADAPTIVE_*; the buffers' layout is in adaptive.comp): in list
// mode, this dispatch traces list entries u_list_offset onwards, of u_list_count.
uniform uint u_adaptive;
uniform uint u_list_offset;
uniform uint u_list_count;

#define OT_RR_START_DEPTH 3u

// Direct light at a diffuse point by one light sample, weighted against BSDF sampling.
vec3 direct_light(Surface s, vec3 albedo, OT_INOUT(Sampler) smp, uint depth, OT_INOUT(uint) rays,
                  OT_INOUT(uint) hits) {
  float u_pick = sampler_1d(smp, bounce_dim(depth, OT_DIM_LIGHT_PICK));
  vec2 u = sampler_2d(smp, bounce_dim(depth, OT_DIM_LIGHT));
  if (params.num_lights == 0u) return vec3(0.0f);
  LightSample ls = sample_light(s.p, u_pick, u);
  vec3 w = ls.point - s.p;
  float dist = length(w);
  vec3 wi = w / dist;
  float cos_s = dot(s.ns, wi);
  if (ls.pdf <= 0.0f || cos_s <= 0.0f || dot(s.ng, wi) <= 0.0f || luminance(ls.emission) <= 0.0f) return vec3(0.0f);
  vec3 from = offset_ray_origin(s.p, s.ng);
  vec3 to = offset_ray_origin(ls.point, dot(ls.normal, wi) < 0.0f ? ls.normal : -ls.normal);
  rays += 1u;
  hits += 1u;  // a shadow ray finds either its light or an occluder
  if (trace_any(from, to - from, 0.0f, 1.0f)) return vec3(0.0f);
  float weight = power_heuristic(ls.pdf, diffuse_pdf(s.ns, wi));
  return albedo * OT_INV_PI * cos_s * ls.emission * (weight / ls.pdf);
}

BsdfSample sample_material(Material m, Surface s, vec3 wo, OT_INOUT(Sampler) smp, uint depth) {
  vec2 u = sampler_2d(smp, bounce_dim(depth, OT_DIM_BSDF));
  if (m.type == OT_MAT_MIRROR) return sample_mirror(m.albedo, s.ns, wo);
  if (m.type == OT_MAT_GLASS) return sample_glass(m.albedo, m.ior, s.front ? s.ns : -s.ns, wo, u.x);
  return sample_diffuse(m.albedo, s.ns, u);
}

// first_object: the object the camera ray hit, or OT_NO_OBJECT (for picking highlights).
vec3 trace_path(uvec2 pixel, OT_INOUT(Sampler) smp, OT_INOUT(uint) rays, OT_INOUT(uint) hits, OT_OUT(uint) first_object) {
  vec3 d = camera_direction(vec2(pixel) + sampler_2d(smp, OT_DIM_PIXEL));
  vec3 o = camera_origin(d);
  vec3 radiance = vec3(0.0f);
  vec3 beta = vec3(1.0f);
  float prev_pdf = 0.0f;
  bool prev_specular = true;
  vec3 prev_p = o;
  bool finished = false;
  first_object = OT_NO_OBJECT;
  for (uint depth = 0u; !finished; ++depth) {
    finished = true;  // every path of this body that does not `continue` ends the path
    Hit hit = trace_closest(o, d, 0.0f, OT_INF);
    rays += 1u;
    if (hit.prim == OT_NO_PRIM) {
      radiance += beta * params.background;
      break;
    }
    hits += 1u;
    Surface s = surface_at(hit, o, d);
    if (depth == 0u) first_object = s.object;
    Material m = materials[s.material];
    if (s.front && luminance(m.emission) > 0.0f) {
      float weight = 1.0f;
      if (!prev_specular) weight = power_heuristic(prev_pdf, light_pdf(hit.prim, prev_p, s.p, s.n_out));
      radiance += beta * m.emission * weight;
    }
    if (depth >= params.max_depth) break;
    vec3 wo = -d;
    if (m.type == OT_MAT_DIFFUSE) radiance += beta * direct_light(s, m.albedo, smp, depth, rays, hits);
    BsdfSample bs = sample_material(m, s, wo, smp, depth);
    float side = dot(bs.wi, s.ng);
    // Only glass may send the path through the surface; a direction below the real surface
    // (possible with shading normals) ends the path.
    if (bs.pdf <= 0.0f || !(side > 0.0f || (m.type == OT_MAT_GLASS && side < 0.0f))) break;
    beta *= bs.weight;
    prev_pdf = bs.pdf;
    prev_specular = bs.specular;
    prev_p = s.p;
    o = offset_ray_origin(s.p, side > 0.0f ? s.ng : -s.ng);
    d = bs.wi;
    if (depth + 1u >= OT_RR_START_DEPTH) {
      float q = min(max(beta.x, max(beta.y, beta.z)), 0.95f);
      if (sampler_1d(smp, bounce_dim(depth, OT_DIM_RR)) >= q) break;
      beta /= q;
    }
    finished = false;
  }
  if (!finished) ot_loop_truncated = 1u;
  return radiance;
}

void main() {
  counters_begin();
  uvec2 pixel = u_tile_origin + gl_GlobalInvocationID.xy;
  bool inside = pixel.x < params.image_width && pixel.y < params.image_height;
  uint pixels = params.image_width * params.image_height;
  if (u_adaptive == OT_ADAPTIVE_LIST) {
    uint k = u_list_offset + gl_WorkGroupID.x * 64u + gl_LocalInvocationIndex;
    inside = k < u_list_count;
    uint listed = inside ? ids[3u * pixels + k] : 0u;
    pixel = uvec2(listed % params.image_width, listed / params.image_width);
  }
  uint index = pixel.y * params.image_width + pixel.x;
  if (inside && u_adaptive == OT_ADAPTIVE_MASK) inside = ids[2u * pixels + index] != 0u;
  uint rays = 0u;
  uint hits = 0u;
  if (inside) {
    Sampler smp = sampler_start(params.seed, index, u_sample_index);
    uint first_object;
    vec3 radiance = trace_path(pixel, smp, rays, hits, first_object);
    if ((params.flags & OT_FLAG_OBJECT_IDS) != 0u) ids[index] = first_object;
    if (ot_loop_truncated != 0u) {
      atomicAdd(group_counters[OT_COUNTER_TRUNCATED], 1u);
    } else if (any(isnan(radiance)) || any(isinf(radiance))) {
      atomicAdd(group_counters[OT_COUNTER_BAD_SAMPLES], 1u);
    } else {
      accum[index] += vec4(radiance, 1.0f);
      // The even samples' sums, from which adaptive.comp estimates each pixel's error.
      if (u_adaptive != OT_ADAPTIVE_OFF && (u_sample_index & 1u) == 0u) accum[pixels + index] += vec4(radiance, 1.0f);
    }
  }
  atomicAdd(group_counters[OT_COUNTER_RAYS], rays);
  atomicAdd(group_counters[OT_COUNTER_RAYS_HIT], hits);
  counters_end();
}
