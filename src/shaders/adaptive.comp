#version 430
// Adaptive sampling's pass between path tracing passes, in two stages (u_stage), each over
// the whole image. The accumulation buffer holds per pixel the sum of all samples and
// their count (accum[i]) and, after it, the sum and count of the samples of even sample
// index (accum[pixels + i]); the id buffer (uint words) holds the object ids (words
// [0, pixels)), then the words this pass writes and pathtrace.comp reads:
//   [pixels, 2 pixels)      converged: 1 where the pixel's error is below the threshold
//   [2 pixels, 3 pixels)    active: 1 where the pixel or one of its 8 neighbours has not converged
//   [3 pixels, 4 pixels)    the list of active pixels (their indices), 4 pixels: its length
// Stage 0 tests each pixel: its error is the difference between the mean of all samples
// and the mean of the even ones (summed over r, g, b), over the square root of the mean's
// r + g + b (the per-pixel error of Dammertz et al. 2010, "A hierarchical automatic
// stopping condition for Monte Carlo global illumination", as Cycles uses it). Stage 1
// dilates the unconverged pixels by one (a 3x3 box) and compacts the active ones into the
// list: a work group's active pixels stay together, so the path tracer's lanes run
// neighbouring pixels. The list's order varies between runs; no pixel's value depends on it.

layout(local_size_x = 8, local_size_y = 8) in;

#include "layout.h"

layout(std430, binding = OT_BINDING_ACCUM) readonly buffer AccumBuffer { vec4 accum[]; };
layout(std430, binding = OT_BINDING_IDS) buffer IdBuffer { uint ids[]; };

uniform uint u_stage;       // 0: the error test; 1: dilation and the list
uniform uvec2 u_size;       // the image's width and height
uniform float u_threshold;  // a pixel converges where its error is below this

shared uint group_active;  // the work group's active pixels
shared uint group_base;    // where they start in the list

bool pixel_converged(uint i, uint pixels) {
  vec4 all = accum[i];
  vec4 even = accum[pixels + i];
  if (all.w <= 0.0f || even.w <= 0.0f) return false;
  vec3 mean = all.xyz / all.w;
  vec3 d = abs(mean - even.xyz / even.w);
  float error = (d.x + d.y + d.z) / (0.0001f + sqrt(max(mean.x + mean.y + mean.z, 0.0f)));
  return error < u_threshold;
}

// Whether any pixel of the 3x3 block around p (clipped to the image) has not converged.
bool near_unconverged(ivec2 p, uint pixels) {
  ivec2 lo = max(p - ivec2(1), ivec2(0));
  ivec2 hi = min(p + ivec2(1), ivec2(u_size) - ivec2(1));
  bool any_open = false;
  for (int y = lo.y; y <= hi.y; ++y)
    for (int x = lo.x; x <= hi.x; ++x) any_open = any_open || ids[pixels + uint(y) * u_size.x + uint(x)] == 0u;
  return any_open;
}

void main() {
  uvec2 p = gl_GlobalInvocationID.xy;
  bool inside = p.x < u_size.x && p.y < u_size.y;
  uint pixels = u_size.x * u_size.y;
  uint i = p.y * u_size.x + p.x;
  if (u_stage == 0u) {
    if (inside) ids[pixels + i] = pixel_converged(i, pixels) ? 1u : 0u;
    return;
  }
  if (gl_LocalInvocationIndex == 0u) group_active = 0u;
  barrier();
  bool is_active = inside && near_unconverged(ivec2(p), pixels);
  uint slot = 0u;
  if (inside) ids[2u * pixels + i] = is_active ? 1u : 0u;
  if (is_active) slot = atomicAdd(group_active, 1u);
  barrier();
  if (gl_LocalInvocationIndex == 0u && group_active > 0u) group_base = atomicAdd(ids[4u * pixels], group_active);
  barrier();
  if (is_active) ids[3u * pixels + group_base + slot] = i;
}
