#version 430
// The first hit's arbitrary output variables (AOVs): per pixel the mean, over u_samples
// camera rays with the path tracer's own pixel positions (sampler.glsl, OT_DIM_PIXEL), of
// the albedo of the material hit, its shading normal (world space, towards the camera) and
// its depth (distance along the view axis). Rays that escape add 0 to albedo and normal;
// depth is the mean over the rays that hit (0 where none did). Three vec4 per pixel:
// (albedo, 0), (normal, 0), (depth, share of rays that hit, 0, 0). A PBR material's
// albedo is its textured base colour, its normal the normal-mapped one (OT_PBR).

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
#include "surface.glsl"
#ifdef OT_PBR
#include "bsdf.glsl"
#include "microfacet.glsl"
#include "pbr_buffers.glsl"
#include "pbr.glsl"
#include "texture_buffers.glsl"
#include "texture.glsl"
#include "pbr_material.glsl"
#include "attributes.glsl"
#endif

layout(std430, binding = OT_BINDING_AOV) writeonly buffer AovBuffer { vec4 aov[]; };

uniform uvec2 u_tile_origin;
uniform uint u_samples;

void main() {
  counters_begin();
  uvec2 pixel = u_tile_origin + gl_GlobalInvocationID.xy;
  if (pixel.x < params.image_width && pixel.y < params.image_height) {
    uint index = pixel.y * params.image_width + pixel.x;
    vec3 albedo = vec3(0.0f);
    vec3 normal = vec3(0.0f);
    float depth = 0.0f;
    uint hits = 0u;
    vec3 axis = normalize(params.cam_forward);
    for (uint k = 0u; k < u_samples; ++k) {
      Sampler smp = sampler_start(params.seed, index, k);
      vec3 d = camera_direction(vec2(pixel) + sampler_2d(smp, OT_DIM_PIXEL));
      vec3 o = camera_origin(d);
      Hit hit = trace_closest(o, d, 0.0f, OT_INF);
      if (hit.prim == OT_NO_PRIM) continue;
      Surface s = surface_at(hit, o, d);
#ifdef OT_PBR
      if (materials[s.material].type == OT_MAT_PBR) {
        HitAttributes a = hit_attributes(hit, s.n_out);
        float lod = cone_lod(params.pixel_spread * hit.t, dot(s.ng, d), a.uv_density);
        PbrSurface ps = pbr_surface(pbr_materials[s.material], a.uv, a.color, s.ns, a.tangent, lod);
        albedo += ps.params.base_color;
        normal += ps.normal;
        depth += dot(s.p - params.cam_position, axis);
        hits += 1u;
        continue;
      }
#endif
      albedo += materials[s.material].albedo;
      normal += s.ns;
      depth += dot(s.p - params.cam_position, axis);
      hits += 1u;
    }
    float n = float(max(u_samples, 1u));
    aov[3u * index] = vec4(albedo / n, 0.0f);
    aov[3u * index + 1u] = vec4(normal / n, 0.0f);
    aov[3u * index + 2u] = vec4(hits > 0u ? depth / float(hits) : 0.0f, float(hits) / n, 0.0f, 0.0f);
    if (ot_loop_truncated != 0u) atomicAdd(group_counters[OT_COUNTER_TRUNCATED], 1u);
  }
  counters_end();
}
