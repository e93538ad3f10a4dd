// Display tone mapping: exposure in EV stops, then a curve, then sRGB encoding. Shared by
// GLSL (display.frag) and C++ (tests/viewer_display_test.cpp holds it against
// image/image.cpp, which writes the PNGs), so the viewer shows what `P` saves.
#ifndef OT_TONEMAP_GLSL
#define OT_TONEMAP_GLSL
// The order of ot::ToneMap.
#define OT_TONEMAP_CLAMP 0u
#define OT_TONEMAP_ACES 1u
#define OT_TONEMAP_REINHARD 2u

vec3 tonemap_curve(vec3 c, uint curve, float exposure_ev) {
  c *= exp2(exposure_ev);
  if (curve == OT_TONEMAP_REINHARD) c = c / (vec3(1.0f) + c);
  // Narkowicz's fit of the ACES filmic curve.
  if (curve == OT_TONEMAP_ACES) c = (c * (2.51f * c + vec3(0.03f))) / (c * (2.43f * c + vec3(0.59f)) + vec3(0.14f));
  return clamp(c, vec3(0.0f), vec3(1.0f));
}

float srgb_encode(float v) { return v <= 0.0031308f ? 12.92f * v : 1.055f * pow(v, 1.0f / 2.4f) - 0.055f; }

vec3 srgb_encode3(vec3 c) { return vec3(srgb_encode(c.x), srgb_encode(c.y), srgb_encode(c.z)); }
#endif
