#version 430
// Ray casting alone: answers a buffer of rays with their closest hits (or, with
// u_any_hit, only whether anything is hit). Used by `octrace raycast` and by the tests
// that compare the accelerators on the GPU.

layout(local_size_x = 64) in;

#include "prelude.glsl"
#include "layout.h"
#include "buffers.glsl"
#include "intersect.glsl"
#include "accel.glsl"

layout(std430, binding = OT_BINDING_RAYS) readonly buffer RayBuffer { RayQuery rays[]; };
layout(std430, binding = OT_BINDING_HITS) writeonly buffer HitBuffer { HitRecord hits[]; };

uniform uint u_ray_count;
uniform uint u_ray_offset;
uniform bool u_any_hit;

void main() {
  counters_begin();
  uint i = u_ray_offset + gl_GlobalInvocationID.x;
  if (i < u_ray_count) {
    RayQuery r = rays[i];
    Hit hit;
    if (u_any_hit) {
      hit = Hit(r.tmax, trace_any(r.origin, r.dir, r.tmin, r.tmax) ? 0u : OT_NO_PRIM, vec2(0.0f));
    } else {
      hit = trace_closest(r.origin, r.dir, r.tmin, r.tmax);
    }
    hits[i] = HitRecord(hit.t, hit.prim, hit.uv.x, hit.uv.y);
    atomicAdd(group_counters[OT_COUNTER_RAYS], 1u);
    if (ot_loop_truncated != 0u) atomicAdd(group_counters[OT_COUNTER_TRUNCATED], 1u);
    if (hit.prim != OT_NO_PRIM) atomicAdd(group_counters[OT_COUNTER_RAYS_HIT], 1u);
  }
  counters_end();
}
