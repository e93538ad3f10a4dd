// The viewer's samples-per-pixel view: each pixel's sample count as a false colour, from
// dark blue (one sample) through cyan, green and yellow to red (max_count samples or more),
// linear in the count; a pixel without samples is black. Shared by GLSL
// (display_resolve.comp) and C++ (tests/viewer_spp_view_test.cpp).
#ifndef OT_SPP_VIEW_GLSL
#define OT_SPP_VIEW_GLSL

// Where `count` lies on the colour ramp, 0 (one sample) to 1 (max_count or more).
float spp_view_position(float count, float max_count) {
  if (max_count <= 1.0f) return 1.0f;
  return clamp((count - 1.0f) / (max_count - 1.0f), 0.0f, 1.0f);
}

// The ramp's five stops, a quarter apart: dark blue, cyan, green, yellow, red.
vec3 spp_view_stop(int i) {
  if (i == 0) return vec3(0.05f, 0.05f, 0.5f);
  if (i == 1) return vec3(0.0f, 0.8f, 1.0f);
  if (i == 2) return vec3(0.1f, 0.9f, 0.1f);
  if (i == 3) return vec3(1.0f, 0.9f, 0.0f);
  return vec3(0.9f, 0.05f, 0.05f);
}

vec3 spp_view_color(float count, float max_count) {
  if (count <= 0.0f) return vec3(0.0f);
  float t = 4.0f * spp_view_position(count, max_count);
  int i = min(int(t), 3);
  return mix(spp_view_stop(i), spp_view_stop(i + 1), t - float(i));
}
#endif
