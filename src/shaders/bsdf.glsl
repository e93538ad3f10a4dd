// The three materials: Lambertian diffuse, ideal mirror, smooth dielectric (exact
// Fresnel, refraction, total internal reflection). Directions point away from the
// surface; n is the shading normal on the side of wo. Shared by GLSL and the C++ tests.

struct BsdfSample {
  vec3 wi;
  vec3 weight;  // f * |cos| / pdf
  float pdf;    // solid angle; 0 for a failed sample
  bool specular;
};

// Unpolarised Fresnel reflectance of a smooth dielectric; eta = n_inside / n_outside and
// cos_i > 0 on the outside. Returns 1 under total internal reflection.
float fresnel_dielectric(float cos_i, float eta) {
  cos_i = clamp(cos_i, -1.0f, 1.0f);
  if (cos_i < 0.0f) {
    eta = 1.0f / eta;
    cos_i = -cos_i;
  }
  float sin2_t = (1.0f - cos_i * cos_i) / (eta * eta);
  if (sin2_t >= 1.0f) return 1.0f;
  float cos_t = sqrt(max(0.0f, 1.0f - sin2_t));
  float r_parl = (eta * cos_i - cos_t) / (eta * cos_i + cos_t);
  float r_perp = (cos_i - eta * cos_t) / (cos_i + eta * cos_t);
  return 0.5f * (r_parl * r_parl + r_perp * r_perp);
}

float diffuse_pdf(vec3 n, vec3 wi) { return pdf_cosine_hemisphere(dot(n, wi)); }

BsdfSample sample_diffuse(vec3 albedo, vec3 n, vec2 u) {
  vec3 wi = local_to_world(sample_cosine_hemisphere(u), n);
  float pdf = diffuse_pdf(n, wi);
  return BsdfSample(wi, pdf > 0.0f ? albedo : vec3(0.0f), pdf, false);
}

BsdfSample sample_mirror(vec3 albedo, vec3 n, vec3 wo) {
  vec3 wi = 2.0f * dot(wo, n) * n - wo;
  return BsdfSample(wi, albedo, 1.0f, true);
}

// n_out: the normal on the outside of the dielectric (not flipped towards wo).
// Reflection or refraction is chosen with the Fresnel probability, so the weight is
// 1 for reflection and tint / eta^2 for refraction (radiance is compressed on entering).
BsdfSample sample_glass(vec3 tint, float ior, vec3 n_out, vec3 wo, float u) {
  float cos_o = dot(wo, n_out);
  bool entering = cos_o > 0.0f;
  float eta = entering ? ior : 1.0f / ior;
  vec3 n = entering ? n_out : -n_out;
  float cos_i = abs(cos_o);
  float fr = fresnel_dielectric(cos_i, eta);
  if (u < fr) return BsdfSample(2.0f * cos_i * n - wo, vec3(1.0f), fr, true);
  float sin2_t = (1.0f - cos_i * cos_i) / (eta * eta);
  float cos_t = sqrt(max(0.0f, 1.0f - sin2_t));
  vec3 wi = -wo / eta + (cos_i / eta - cos_t) * n;
  return BsdfSample(normalize(wi), tint / (eta * eta), 1.0f - fr, true);
}
