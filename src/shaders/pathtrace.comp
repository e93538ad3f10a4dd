#version 430
// The path tracer: one sample per pixel of one tile per dispatch, added to the
// accumulation buffer (rgb sum, sample count). An iterative path loop with next-event
// estimation on non-delta surfaces, combined with BSDF sampling by multiple importance
// sampling (power heuristic), and Russian roulette. The accelerator is chosen at compile
// time: trace_closest / trace_any come from exactly one trace_*.glsl.
// Variants (scene_buffers.h): OT_PBR adds glTF materials (textures, vertex attributes,
// the glTF BSDF); OT_ALPHA their cut-outs, which camera, path and shadow rays pass through;
// OT_ENVIRONMENT the environment light, sampled beside the emitters (one of them chosen
// per light sample) and seen by rays that leave the scene.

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
#ifdef OT_PBR
#include "microfacet.glsl"
#include "pbr_buffers.glsl"
#include "pbr.glsl"
#include "texture_buffers.glsl"
#include "texture.glsl"
#include "pbr_material.glsl"
#include "attributes.glsl"
#endif
#ifdef OT_ENVIRONMENT
#include "environment_buffer.glsl"
#include "environment.glsl"
#endif

layout(std430, binding = OT_BINDING_ACCUM) buffer AccumBuffer { vec4 accum[]; };
layout(std430, binding = OT_BINDING_IDS) buffer IdBuffer { uint ids[]; };

uniform uvec2 u_tile_origin;
// Work group i covers row (a chunk of the list: chunk) i * u_group_stride mod their count,
// so that every run of ids spreads over the tile (render/group_order.h).
uniform uint u_group_stride;
// Each invocation traces samples u_sample_index .. u_sample_index + u_sample_count - 1 of
// its pixel, adding each to the pixel in that order (the same sums for any count).
uniform uint u_sample_index;
uniform uint u_sample_count;
// Adaptive sampling (OT_ADAPTIVE_*; the buffers' layout is in adaptive.comp): in list
// mode, this dispatch traces list entries u_list_offset onwards, of u_list_count.
uniform uint u_adaptive;
uniform uint u_list_offset;
uniform uint u_list_count;

// Russian roulette: a path whose throughput is at least this goes on; below it, it goes
// on with probability throughput / this. On cornell-bunny (64 spp, depth 8) relMSE x rays
// was 1.58x lower than with survival = throughput from the third bounce, and 1.23x lower
// than with no roulette (docs/bench/log/2026-12-22-light-sampling-and-roulette.md).
#define OT_RR_THROUGHPUT 0.25f
// Camera rays start as cones of zero width: the jittered positions of a pixel's samples
// already average the texture over the pixel (as Cycles, which samples full-resolution
// textures, does). A cone of a whole pixel's angle (params.pixel_spread) would blur by a
// texel's width on top of that: on DamagedHelmet beside Cycles, -18.3 dB with it, -20.6 dB
// with a quarter of it, -23.6 dB without (docs/fidelity). Bounces widen the cone.
#define OT_CAMERA_CONE_SPREAD 0.0f
// The most cut-outs (alpha MASK / BLEND) one ray passes before it counts as blocked.
#define OT_ALPHA_PASSES 16u

// The material at a hit: the scene's Material, and for a PBR material its textured
// parameters and shading normal (outward).
struct Shade {
  Material m;
  vec3 emission;
#ifdef OT_PBR
  PbrSurface pbr;
#endif
};

// The ray cone of a path (ray cones for texture filtering): width at the last hit, spread angle.
struct Cone {
  float width;
  float spread;
};

#ifdef OT_PBR
// Transmitting materials see the outward normal (pbr.glsl then knows inside from
// outside); opaque ones the normal on the side the ray came from (two-sided surfaces),
// their normal-mapped normals turned as far as keeps the mirror image of wo above the
// surface (valid_reflection_normal).
PbrSurface pbr_at(Hit hit, Surface s, float cone_width, vec3 wo) {
  HitAttributes a = hit_attributes(hit, s.n_out);
  PbrMaterial pm = pbr_materials[s.material];
  vec3 n = pm.transmission > 0.0f && !s.front ? -s.ns : s.ns;
  PbrSurface ps = pbr_surface(pm, a.uv, a.color, n, a.tangent, cone_lod(cone_width, dot(s.ng, -wo), a.uv_density));
  if (pm.transmission <= 0.0f) {
    if (pm.normal_texture.texture != OT_NO_TEXTURE) ps.normal = valid_reflection_normal(s.ng, wo, ps.normal);
    if (pm.clearcoat_normal_texture.texture != OT_NO_TEXTURE)
      ps.params.clearcoat_normal = valid_reflection_normal(s.ng, wo, ps.params.clearcoat_normal);
  }
  return ps;
}
#endif

Shade shade_at(Hit hit, Surface s, Cone cone, vec3 wo) {
  Shade sh;
  sh.m = materials[s.material];
  sh.emission = sh.m.emission;
#ifdef OT_PBR
  if (sh.m.type == OT_MAT_PBR) {
    sh.pbr = pbr_at(hit, s, cone.width, wo);
    sh.emission = sh.pbr.emission;
  }
#endif
  return sh;
}

#ifdef OT_ALPHA
// A uniform number for the coverage test of one cut-out a ray meets (BLEND's stochastic
// transparency), fixed by the sample, the bounce and how many cut-outs came before.
float coverage_u(Sampler smp, uint depth, uint pass) {
  uint h = ot_hash(smp.pixel_seed ^ ot_hash(smp.index * 0x9E3779B9u ^ ot_hash(depth * OT_ALPHA_PASSES + pass)));
  return float(h >> 8u) * (1.0f / 16777216.0f);
}

// Whether a ray passes through the surface s it hit (a hole of a MASK, or a BLEND's coverage).
bool passes_through(Hit hit, Surface s, float u) {
  if (materials[s.material].type != OT_MAT_PBR) return false;
  PbrMaterial pm = pbr_materials[s.material];
  if ((pm.flags & OT_PBR_ALPHA_MODE_MASK) == OT_ALPHA_OPAQUE) return false;
  HitAttributes a = hit_attributes(hit, s.n_out);
  float alpha = pm.base_color.w * a.color.w * pbr_texture(pm.base_color_texture, a.uv, -100.0f, vec4(1.0f)).w;
  return pbr_passes_through(pbr_coverage(pm, alpha), u);
}
#endif

// The closest surface along a ray that stops it (cut-outs let it through); o moves past
// the cut-outs passed, so that surface_at sees the ray that hit.
Hit trace_surface(OT_INOUT(vec3) o, vec3 d, Sampler smp, uint depth, OT_INOUT(uint) rays) {
  Hit hit = trace_closest(o, d, 0.0f, OT_INF);
#ifdef OT_ALPHA
  for (uint pass = 0u; hit.prim != OT_NO_PRIM && pass < OT_ALPHA_PASSES; ++pass) {
    Surface s = surface_at(hit, o, d);
    if (!passes_through(hit, s, coverage_u(smp, depth, pass))) break;
    o = offset_ray_origin(s.p, -s.ng);
    hit = trace_closest(o, d, 0.0f, OT_INF);
    rays += 1u;
  }
#endif
  return hit;
}

// Whether anything blocks the segment from -> to, or with `infinite` the ray from `from`
// along the unit direction `to` (cut-outs let light through).
bool occluded(vec3 from, vec3 to, bool infinite, Sampler smp, uint depth) {
  vec3 d = infinite ? to : to - from;
  float tmax = infinite ? OT_INF : 1.0f;
#ifdef OT_ALPHA
  for (uint pass = 0u; pass < OT_ALPHA_PASSES; ++pass) {
    Hit hit = trace_closest(from, d, 0.0f, tmax);
    if (hit.prim == OT_NO_PRIM) return false;
    Surface s = surface_at(hit, from, d);
    if (!passes_through(hit, s, coverage_u(smp, depth + 64u, pass))) return true;
    from = offset_ray_origin(s.p, -s.ng);
    if (!infinite) d = to - from;
  }
  return true;
#else
  return trace_any(from, d, 0.0f, tmax);
#endif
}

#ifdef OT_ENVIRONMENT
// The probability that a light sample goes to the environment rather than an emitter.
float env_selection() { return params.num_lights == 0u ? 1.0f : 0.5f; }
float emitter_selection() { return 1.0f - env_selection(); }
#else
float emitter_selection() { return 1.0f; }
#endif

// Radiance reaching a ray that leaves the scene.
vec3 escaped(vec3 d, uint depth, bool prev_specular, float prev_pdf) {
#ifdef OT_ENVIRONMENT
  if (depth == 0u && (params.flags & OT_FLAG_ENV_HIDDEN) != 0u) return params.background;
  float weight = 1.0f;
  if (!prev_specular) weight = power_heuristic(prev_pdf, env_selection() * env_pdf(d));
  return env_eval(d) * weight;
#else
  return params.background;
#endif
}

// f cos and the BSDF-sampling density of a non-delta material towards wi.
vec4 material_eval(Shade sh, Surface s, vec3 wo, vec3 wi) {
#ifdef OT_PBR
  if (sh.m.type == OT_MAT_PBR) {
    return vec4(pbr_eval(sh.pbr.params, sh.pbr.normal, wo, wi), pbr_pdf(sh.pbr.params, sh.pbr.normal, wo, wi));
  }
#endif
  return vec4(sh.m.albedo * OT_INV_PI * dot(s.ns, wi), diffuse_pdf(s.ns, wi));
}

// Whether light from wi can reach the material: from the side the path came from, or
// through a transmitting PBR material.
bool accepts(Shade sh, Surface s, vec3 wi) {
#ifdef OT_PBR
  if (sh.m.type == OT_MAT_PBR) return sh.pbr.params.transmission > 0.0f || dot(s.ng, wi) > 0.0f;
#endif
  return dot(s.ns, wi) > 0.0f && dot(s.ng, wi) > 0.0f;
}

// The radiance an emitter sample sends (PBR emitters: their textured emission there).
vec3 light_emission(LightSample ls) {
#ifdef OT_PBR
  uint material = prim_material(ls.prim);
  if (materials[material].type == OT_MAT_PBR && luminance(ls.emission) > 0.0f) {
    HitAttributes a = hit_attributes(Hit(0.0f, ls.prim, ls.bary), ls.normal);
    PbrMaterial pm = pbr_materials[material];
    vec4 e = pbr_texture(pm.emission_texture, a.uv, -100.0f, vec4(1.0f));
    return pm.emission * vec3(e.x, e.y, e.z);
  }
#endif
  return ls.emission;
}

// One light sample: the direction, the radiance arriving along it and its density (solid
// angle, including the choice of light), and the point to test visibility to (for the
// environment: none, the ray is unbounded).
struct Incident {
  vec3 wi;
  vec3 radiance;
  float pdf;
  vec3 to;
  bool infinite;
};

Incident sample_incident(Surface s, float u_pick, vec2 u) {
  Incident inc = Incident(vec3(0.0f, 0.0f, 1.0f), vec3(0.0f), 0.0f, s.p, false);
#ifdef OT_ENVIRONMENT
  float p_env = env_selection();
  if (u_pick < p_env) {
    EnvSample es = env_sample(u);
    return Incident(es.dir, es.radiance, es.pdf * p_env, es.dir, true);
  }
  u_pick = min((u_pick - p_env) / (1.0f - p_env), 0.99999994f);
#endif
  if (params.num_lights == 0u) return inc;
  LightSample ls = sample_light(s.p, u_pick, u);
  vec3 w = ls.point - s.p;
  inc.wi = w / length(w);
  inc.radiance = light_emission(ls);
  inc.pdf = ls.pdf * emitter_selection();
  inc.to = offset_ray_origin(ls.point, dot(ls.normal, inc.wi) < 0.0f ? ls.normal : -ls.normal);
  return inc;
}

// Direct light at a non-delta point by one light sample, weighted against BSDF sampling.
vec3 direct_light(Surface s, Shade sh, vec3 wo, OT_INOUT(Sampler) smp, uint depth, OT_INOUT(uint) rays,
                  OT_INOUT(uint) hits) {
  float u_pick = sampler_1d(smp, bounce_dim(depth, OT_DIM_LIGHT_PICK));
  vec2 u = sampler_2d(smp, bounce_dim(depth, OT_DIM_LIGHT));
  Incident inc = sample_incident(s, u_pick, u);
  if (inc.pdf <= 0.0f || !accepts(sh, s, inc.wi) || luminance(inc.radiance) <= 0.0f) return vec3(0.0f);
  vec3 from = offset_ray_origin(s.p, dot(s.ng, inc.wi) > 0.0f ? s.ng : -s.ng);
  rays += 1u;
  hits += 1u;  // a shadow ray finds either its light or an occluder
  if (occluded(from, inc.to, inc.infinite, smp, depth)) return vec3(0.0f);
  vec4 f = material_eval(sh, s, wo, inc.wi);
  float weight = power_heuristic(inc.pdf, f.w);
  return vec3(f) * inc.radiance * (weight / inc.pdf);
}

BsdfSample sample_material(Shade sh, Surface s, vec3 wo, OT_INOUT(Sampler) smp, uint depth) {
  vec2 u = sampler_2d(smp, bounce_dim(depth, OT_DIM_BSDF));
  Material m = sh.m;
  if (m.type == OT_MAT_MIRROR) return sample_mirror(m.albedo, s.ns, wo);
  if (m.type == OT_MAT_GLASS) return sample_glass(m.albedo, m.ior, s.front ? s.ns : -s.ns, wo, u.x);
#ifdef OT_PBR
  if (m.type == OT_MAT_PBR) {
    float u_lobe = sampler_1d(smp, bounce_dim(depth, OT_DIM_BSDF_LOBE));
    return pbr_sample(sh.pbr.params, sh.pbr.normal, wo, vec3(u_lobe, u));
  }
#endif
  return sample_diffuse(m.albedo, s.ns, u);
}

// Whether a sampled direction may continue the path: glass and transmitting PBR materials
// may send it through the surface; a direction below the real surface otherwise (possible
// with shading normals) ends the path.
bool continues(Shade sh, float side) {
  if (side > 0.0f) return true;
  bool through = sh.m.type == OT_MAT_GLASS;
#ifdef OT_PBR
  through = through || (sh.m.type == OT_MAT_PBR && sh.pbr.params.transmission > 0.0f);
#endif
  return through && side < 0.0f;
}

bool has_smooth_bsdf(Shade sh) { return sh.m.type == OT_MAT_DIFFUSE || sh.m.type == OT_MAT_PBR; }

// The first ray of a pixel sample: through a jittered point of the pixel, from the lens.
void camera_ray(uvec2 pixel, OT_INOUT(Sampler) smp, OT_OUT(vec3) o, OT_OUT(vec3) d) {
  d = camera_direction(vec2(pixel) + sampler_2d(smp, OT_DIM_PIXEL));
  o = camera_origin(d);
  if (params.aperture_radius > 0.0f) camera_thin_lens(o, d, sampler_2d(smp, OT_DIM_LENS));
}

// A path in flight: the ray to trace next and what the path carries.
struct Path {
  vec3 o;
  vec3 d;
  vec3 radiance;
  vec3 beta;
  float prev_pdf;
  bool prev_specular;
  vec3 prev_p;
  Cone cone;
  uint depth;
};

Path path_start(uvec2 pixel, OT_INOUT(Sampler) smp) {
  Path path;
  camera_ray(pixel, smp, path.o, path.d);
  path.radiance = vec3(0.0f);
  path.beta = vec3(1.0f);
  path.prev_pdf = 0.0f;
  path.prev_specular = true;
  path.prev_p = path.o;
  path.cone = Cone(0.0f, OT_CAMERA_CONE_SPREAD);
  path.depth = 0u;
  return path;
}

// One bounce of a path: traces its ray, adds what it finds, and samples the next ray.
// Returns whether the path has ended. first_object: the object the camera ray hit, or
// OT_NO_OBJECT (for picking highlights), set at depth 0.
bool path_step(OT_INOUT(Path) path, OT_INOUT(Sampler) smp, OT_INOUT(uint) rays, OT_INOUT(uint) hits,
               OT_INOUT(uint) first_object) {
  uint depth = path.depth;
  vec3 d = path.d;
  Hit hit = trace_surface(path.o, d, smp, depth, rays);
  rays += 1u;
  if (hit.prim == OT_NO_PRIM) {
    path.radiance += path.beta * escaped(d, depth, path.prev_specular, path.prev_pdf);
    return true;
  }
  hits += 1u;
  Surface s = surface_at(hit, path.o, d);
  if (depth == 0u) first_object = s.object;
#ifdef OT_PBR
  path.cone.width += path.cone.spread * hit.t;
#endif
  Shade sh = shade_at(hit, s, path.cone, -d);
  if (s.front && luminance(sh.emission) > 0.0f) {
    float weight = 1.0f;
    if (!path.prev_specular)
      weight = power_heuristic(path.prev_pdf, emitter_selection() * light_pdf(hit.prim, path.prev_p, s.p, s.n_out));
    path.radiance += path.beta * sh.emission * weight;
  }
  if (depth >= params.max_depth) return true;
  vec3 wo = -d;
  if (has_smooth_bsdf(sh)) path.radiance += path.beta * direct_light(s, sh, wo, smp, depth, rays, hits);
  BsdfSample bs = sample_material(sh, s, wo, smp, depth);
  float side = dot(bs.wi, s.ng);
  if (bs.pdf <= 0.0f || !continues(sh, side)) return true;
  path.beta *= bs.weight;
  path.prev_pdf = bs.pdf;
  path.prev_specular = bs.specular;
  path.prev_p = s.p;
#ifdef OT_PBR
  // A scattering lobe widens the cone; a delta one keeps it (flat-mirror approximation).
  if (!bs.specular) path.cone.spread += sh.m.type == OT_MAT_DIFFUSE ? 1.0f : 0.25f;
#endif
  path.o = offset_ray_origin(s.p, side > 0.0f ? s.ng : -s.ng);
  path.d = bs.wi;
  float q = max(path.beta.x, max(path.beta.y, path.beta.z)) / OT_RR_THROUGHPUT;
  if (q < 1.0f) {
    if (sampler_1d(smp, bounce_dim(depth, OT_DIM_RR)) >= q) return true;
    path.beta /= q;
  }
  path.depth = depth + 1u;
  return false;
}

// Adds a finished sample to its pixel: dropped (and counted) if the driver cut a loop of
// it short or it is not finite. The even samples also go to the half buffer, from which
// adaptive.comp estimates each pixel's error.
void add_sample(uint index, uint pixels, uint sample_index, vec3 radiance) {
  if (ot_loop_truncated != 0u) {
    atomicAdd(group_counters[OT_COUNTER_TRUNCATED], 1u);
  } else if (any(isnan(radiance)) || any(isinf(radiance))) {
    atomicAdd(group_counters[OT_COUNTER_BAD_SAMPLES], 1u);
  } else {
    accum[index] += vec4(radiance, 1.0f);
    if (u_adaptive != OT_ADAPTIVE_OFF && (sample_index & 1u) == 0u) accum[pixels + index] += vec4(radiance, 1.0f);
  }
  ot_loop_truncated = 0u;
}

void main() {
  counters_begin();
  uint row = (gl_WorkGroupID.y * u_group_stride) % gl_NumWorkGroups.y;
  uvec2 pixel = u_tile_origin + uvec2(gl_WorkGroupID.x, row) * gl_WorkGroupSize.xy + gl_LocalInvocationID.xy;
  bool inside = pixel.x < params.image_width && pixel.y < params.image_height;
  uint pixels = params.image_width * params.image_height;
  if (u_adaptive == OT_ADAPTIVE_LIST) {
    uint chunk = (gl_WorkGroupID.x * u_group_stride) % gl_NumWorkGroups.x;
    uint k = u_list_offset + chunk * 64u + gl_LocalInvocationIndex;
    inside = k < u_list_count;
    uint listed = inside ? ids[3u * pixels + k] : 0u;
    pixel = uvec2(listed % params.image_width, listed / params.image_width);
  }
  uint index = pixel.y * params.image_width + pixel.x;
  if (inside && u_adaptive == OT_ADAPTIVE_MASK) inside = ids[2u * pixels + index] != 0u;
  uint rays = 0u;
  uint hits = 0u;
  if (inside) {
    uint first_object = OT_NO_OBJECT;  // what the first sample's camera ray hit
    uint done = 0u;
    Sampler smp = sampler_start(params.seed, index, u_sample_index);
    Path path = path_start(pixel, smp);
    uint most_steps = u_sample_count * (params.max_depth + 1u);
    if (u_sample_count == 1u) {
      // One sample: the path alone, added once it has ended.
      bool ended = false;
      for (uint steps = 0u; !ended && steps < most_steps; ++steps)
        ended = path_step(path, smp, rays, hits, first_object);
      if (ended) add_sample(index, pixels, u_sample_index, path.radiance);
      done = ended ? 1u : 0u;
    } else {
      // Path regeneration: a lane whose path ends starts its pixel's next sample at once,
      // so that SIMD lanes in lock step do not wait for the longest path of their group.
      for (uint steps = 0u; done < u_sample_count && steps < most_steps; ++steps) {
        uint object = first_object;
        bool ended = path_step(path, smp, rays, hits, object);
        if (done == 0u) first_object = object;
        if (!ended) continue;
        add_sample(index, pixels, u_sample_index + done, path.radiance);
        ++done;
        if (done < u_sample_count) {
          smp = sampler_start(params.seed, index, u_sample_index + done);
          path = path_start(pixel, smp);
        }
      }
    }
    if (done < u_sample_count) atomicAdd(group_counters[OT_COUNTER_TRUNCATED], 1u);
    if ((params.flags & OT_FLAG_OBJECT_IDS) != 0u) ids[index] = first_object;
  }
  atomicAdd(group_counters[OT_COUNTER_RAYS], rays);
  atomicAdd(group_counters[OT_COUNTER_RAYS_HIT], hits);
  counters_end();
}
