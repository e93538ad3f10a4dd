#version 430
// The viewer's display, step 1 of 2: the path tracer's accumulation (rgb sum, sample count
// per pixel) resolved into an 8-bit image of the same size: the mean, tone mapped and sRGB
// encoded, with the selected object tinted and outlined from the object-id buffer. Pixels
// without samples yet show the image kept from before the last reset (at its own size,
// filtered bilinearly), so the screen never flashes black while tiles refill it. Each
// frame resolves only the rows the tracer touched; display.frag then scales the image to
// the window. The samples-per-pixel view shows each pixel's sample count instead
// (spp_view.glsl).

layout(local_size_x = 8, local_size_y = 8) in;

#include "prelude.glsl"
#include "layout.h"
#include "tonemap.glsl"
#include "spp_view.glsl"

// Bindings are the display's own; the renderer binds its buffers again before each dispatch.
layout(std430, binding = 0) readonly buffer LiveBuffer { vec4 live[]; };
layout(std430, binding = 1) readonly buffer IdBuffer { uint ids[]; };
layout(std430, binding = 2) readonly buffer KeptBuffer { vec4 kept[]; };
layout(rgba8, binding = 0) writeonly uniform image2D u_image;  // row 0 at the bottom, as GL shows it

uniform ivec2 u_origin;     // the first pixel of the region resolved (image pixels, y down)
uniform int u_row_end;      // the row after its last
uniform ivec2 u_live_size;  // the live accumulation's size, and the image's
uniform ivec2 u_kept_size;  // the kept image's size; 0 x 0 when there is none
uniform uint u_curve;       // OT_TONEMAP_*
uniform float u_exposure;
uniform uint u_selected;  // object to highlight, OT_NO_OBJECT for none
uniform uint u_has_ids;   // whether the id buffer holds one id per live pixel
uniform uint u_spp_view;  // 1: the samples-per-pixel view, red at u_spp_max samples
uniform float u_spp_max;

// The kept image's mean colour at position p (its pixels, y down), filtered bilinearly over
// the four nearest pixels that hold samples; black where none does.
vec3 kept_color(vec2 p) {
  vec2 f = p - vec2(0.5f);
  ivec2 q = ivec2(floor(f));
  vec2 t = f - vec2(q);
  vec3 sum = vec3(0.0f);
  float weight = 0.0f;
  for (int k = 0; k < 4; ++k) {
    ivec2 o = ivec2(k & 1, k >> 1);
    float w = (o.x == 1 ? t.x : 1.0f - t.x) * (o.y == 1 ? t.y : 1.0f - t.y);
    if (w <= 0.0f) continue;
    ivec2 c = clamp(q + o, ivec2(0), u_kept_size - ivec2(1));
    vec4 a = kept[c.y * u_kept_size.x + c.x];
    if (a.w > 0.0f) {
      sum += w * (a.xyz / a.w);
      weight += w;
    }
  }
  return weight > 0.0f ? sum / weight : vec3(0.0f);
}

// Whether the pixel at q shows another object than the selected one; a pixel without
// samples yet holds an id from before (or none) and counts as showing it.
bool other_at(ivec2 q) {
  q = clamp(q, ivec2(0), u_live_size - ivec2(1));
  int i = q.y * u_live_size.x + q.x;
  return live[i].w > 0.0f && ids[i] != u_selected;
}

void main() {
  ivec2 q = u_origin + ivec2(gl_GlobalInvocationID.xy);
  if (q.x >= u_live_size.x || q.y >= min(u_row_end, u_live_size.y)) return;
  vec4 a = live[q.y * u_live_size.x + q.x];
  vec3 mean = vec3(0.0f);
  if (a.w > 0.0f) {
    mean = a.xyz / a.w;
  } else if (u_kept_size.x > 0) {
    mean = kept_color((vec2(q) + vec2(0.5f)) / vec2(u_live_size) * vec2(u_kept_size));
  }
  vec3 color = srgb_encode3(tonemap_curve(mean, u_curve, u_exposure));
  if (u_spp_view != 0u) color = spp_view_color(a.w, u_spp_max);

  // The highlight, where this pixel's id is current (it has samples).
  if (u_selected != OT_NO_OBJECT && u_has_ids != 0u && a.w > 0.0f && ids[q.y * u_live_size.x + q.x] == u_selected) {
    bool edge = other_at(q + ivec2(1, 0)) || other_at(q - ivec2(1, 0)) || other_at(q + ivec2(0, 1)) ||
                other_at(q - ivec2(0, 1));
    const vec3 highlight = vec3(1.0f, 0.55f, 0.1f);
    color = edge ? highlight : mix(color, highlight, 0.25f);
  }
  imageStore(u_image, ivec2(q.x, u_live_size.y - 1 - q.y), vec4(color, 1.0f));
}
