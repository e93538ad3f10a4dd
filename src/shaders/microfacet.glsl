// The GGX (Trowbridge-Reitz) microfacet model, isotropic, and Schlick's Fresnel: the
// pieces of the glTF 2.0 metallic-roughness BSDF (pbr.glsl). Shared by GLSL and the C++
// tests (needs sampling.glsl first).
// Conventions: a local frame with z along the (shading or clear-coat) normal; cosines are
// of directions pointing away from the surface; alpha = roughness^2 (glTF), alpha > 0 here
// (pbr.glsl treats alpha below OT_GGX_DELTA_ALPHA as a delta lobe instead).
// - ggx_d: the normal distribution D(h), normalised so that its integral of D cos(theta_h)
//   over the hemisphere is 1.
// - ggx_lambda, ggx_g1, ggx_g2: Smith's masking, and the height-correlated masking-shadowing
//   G2 = 1 / (1 + Lambda(o) + Lambda(i)) (Heitz 2014).
// - ggx_sample_vndf / ggx_pdf_vndf: visible normals seen from wo by the spherical caps of
//   Dupuy and Benyoub 2023; density D_wo(h) = G1(wo) max(0, wo.h) D(h) / wo.z.

#define OT_GGX_DELTA_ALPHA 1e-3f

float ggx_d(float cos_h, float alpha) {
  if (cos_h <= 0.0f) return 0.0f;
  float a2 = alpha * alpha;
  float c2 = cos_h * cos_h;
  float k = c2 * (a2 - 1.0f) + 1.0f;
  return a2 / (OT_PI * k * k);
}

// Lambda(w) = (sqrt(1 + alpha^2 tan^2(theta)) - 1) / 2, written without the tangent.
float ggx_lambda(float cos_w, float alpha) {
  float c2 = max(cos_w * cos_w, 1e-12f);
  float t2 = max(0.0f, 1.0f - c2) / c2;
  return 0.5f * (sqrt(1.0f + alpha * alpha * t2) - 1.0f);
}

float ggx_g1(float cos_w, float alpha) { return 1.0f / (1.0f + ggx_lambda(cos_w, alpha)); }

float ggx_g2(float cos_o, float cos_i, float alpha) {
  return 1.0f / (1.0f + ggx_lambda(cos_o, alpha) + ggx_lambda(cos_i, alpha));
}

// A visible normal for wo (wo.z > 0) from two uniform numbers.
vec3 ggx_sample_vndf(vec3 wo, float alpha, vec2 u) {
  vec3 v = normalize(vec3(alpha * wo.x, alpha * wo.y, wo.z));  // the view in the unit-roughness space
  float phi = 2.0f * OT_PI * u.x;
  float z = (1.0f - u.y) * (1.0f + v.z) - v.z;  // a spherical cap of directions below -v
  float sin_theta = sqrt(clamp(1.0f - z * z, 0.0f, 1.0f));
  vec3 h = vec3(sin_theta * cos(phi), sin_theta * sin(phi), z) + v;
  return normalize(vec3(alpha * h.x, alpha * h.y, max(h.z, 0.0f)));
}

float ggx_pdf_vndf(vec3 wo, vec3 h, float alpha) {
  float cos_oh = dot(wo, h);
  if (wo.z <= 0.0f || cos_oh <= 0.0f) return 0.0f;
  return ggx_g1(wo.z, alpha) * cos_oh * ggx_d(h.z, alpha) / wo.z;
}

float fresnel_schlick(float f0, float cos_i) {
  float m = clamp(1.0f - cos_i, 0.0f, 1.0f);
  float m2 = m * m;
  return f0 + (1.0f - f0) * m2 * m2 * m;
}

vec3 fresnel_schlick_rgb(vec3 f0, float cos_i) {
  float m = clamp(1.0f - cos_i, 0.0f, 1.0f);
  float m2 = m * m;
  return f0 + (vec3(1.0f) - f0) * (m2 * m2 * m);
}

// F0 of a dielectric of relative index eta at normal incidence: 0.04 at 1.5.
float f0_from_ior(float eta) {
  float r = (eta - 1.0f) / (eta + 1.0f);
  return r * r;
}

// Schlick's approximation for a dielectric interface seen at cos_i (> 0) from the side
// whose relative index is eta = n_other / n_this. From the denser side (eta < 1) it takes
// the cosine of the transmitted direction, so both sides of one refraction agree, and it
// is 1 under total internal reflection.
float fresnel_schlick_dielectric(float cos_i, float eta) {
  float c = clamp(cos_i, 0.0f, 1.0f);
  if (eta < 1.0f) {
    float sin2_t = (1.0f - c * c) / (eta * eta);
    if (sin2_t >= 1.0f) return 1.0f;
    c = sqrt(1.0f - sin2_t);
  }
  return fresnel_schlick(f0_from_ior(eta), c);
}
