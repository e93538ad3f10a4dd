// The glTF 2.0 metallic-roughness BSDF (specification, Appendix B) with
// KHR_materials_ior, KHR_materials_transmission and KHR_materials_clearcoat: evaluation,
// density and sampling. Shared by GLSL and the C++ tests (needs sampling.glsl, bsdf.glsl
// for BsdfSample, and microfacet.glsl first).
//
// The model, with alpha = roughness^2, GGX D, height-correlated Smith G2 and Schlick F:
//   specular   = D G2 / (4 |cos_o| |cos_i|)          (the microfacet BRDF without F)
//   metal      = F(base_color, wo.h) specular
//   dielectric = F_d(wo.h) specular + (1 - transmission) w_d base_color / pi
//                + transmission base_color btdf,      F_d from f0 = ((ior-1)/(ior+1))^2
//   w_d        = (1 - E_s(cos_o)) (1 - E_s(cos_i)) / (1 - E_s_avg) (pbr_diffuse_weight), in
//                place of Appendix B's 1 - F_d(wo.h), which creates energy at grazing angles;
//                E_s is the directional albedo of the specular lobe F_d specular (Schlick's
//                F on the half vector: f0 E + (1 - f0) E5 from the energy table; F_d(cos)
//                itself for a delta lobe), so the base gets exactly the light that the
//                specular lobe does not reflect, at every roughness
//   btdf       = Walter et al. 2007 rough dielectric transmission (GGX, the same alpha) with
//                1 - F_d on the microfacet, divided by eta^2 (radiance)
//   material   = mix(dielectric, metal, metallic)
//   coated     = (1 - clearcoat F_c) material + clearcoat F_c specular_c,  F_c = Schlick(0.04)
//                on the half vector (reflection) or on the coat normal (transmission): reciprocal,
//                where KHR_materials_clearcoat's fresnel_coat (F_c of clearcoat_normal.wo) is not;
//                specular_c with alpha_c = clearcoat_roughness^2 about clearcoat_normal, its
//                cosine taken about that normal.
//   metal     += Kulla and Conty's multiple-scattering term (ggx_multiple_scattering),
//                sampled with the diffuse lobe (cosine-weighted): single scattering alone
//                keeps 88 % of the energy at roughness 0.5 and 41 % at roughness 1, averaged
//                over directions (tests/pbr_test.cpp SingleScatterEnergyLoss prints the
//                figures); with the term a white metal keeps 100 % (within 1 %).
// Reads ggx_energy_at() (scene/ggx_energy.h's table; pbr_buffers.glsl declares it in GLSL).
// Directions point away from the surface. n is the outward shading normal (not flipped
// towards wo): wo below it is inside the material, eta flips to 1 / ior, and the reflecting
// lobes act about -n (double-sided); the coat exists only on the outside.
// A lobe whose alpha is below OT_GGX_DELTA_ALPHA (1e-3: roughness below 0.032) is a delta:
// pbr_eval and pbr_pdf leave it out, pbr_sample returns it flagged specular with pdf = its
// selection probability, so roughness 0 is a clean mirror or smooth glass (no NaN, no black).
// Lobes are chosen by estimates from wo alone (pbr_lobe_probabilities); every lobe that can
// contribute has a positive probability, and the sample's weight is eval / pdf of the
// one-sample mixture, so pbr_eval / pbr_pdf are what MIS with light sampling needs.

struct PbrParams {
  vec3 base_color;
  float metallic;
  float roughness;
  float ior;
  float transmission;
  float clearcoat;
  float clearcoat_roughness;
  vec3 clearcoat_normal;  // outward, unit; the shading normal where the file gives none
};

// The frames of one evaluation: the base normal on the side of wo, and the coat's.
struct PbrFrame {
  vec3 n;      // base normal, flipped to wo's side
  vec3 nc;     // coat normal (outside only)
  float eta;   // ior across the interface, seen from wo's side
  bool coat;   // wo is outside and the coat faces it
  float cos_o; // dot(n, wo) > 0
};

PbrFrame pbr_frame(PbrParams m, vec3 n_out, vec3 wo) {
  float c = dot(n_out, wo);
  bool outside = c >= 0.0f;
  PbrFrame fr;
  fr.n = outside ? n_out : -n_out;
  fr.nc = m.clearcoat_normal;
  fr.eta = outside ? m.ior : 1.0f / m.ior;
  fr.coat = outside && m.clearcoat > 0.0f && dot(m.clearcoat_normal, wo) > 0.0f;
  fr.cos_o = abs(c);
  return fr;
}

float pbr_alpha(float roughness) { return clamp(roughness, 0.0f, 1.0f) * clamp(roughness, 0.0f, 1.0f); }

// The energy table (ggx_energy_at(), layout.h): E(mu, alpha) bilinear, E_avg(alpha) linear.
// base 0 reads E and E_avg, base OT_GGX_ENERGY_E5 reads E5 and E5_avg.
float ggx_table_albedo(uint base, float mu, float alpha) {
  float n1 = float(OT_GGX_ENERGY_N - 1);
  vec2 x = clamp(vec2(mu, alpha), 0.0f, 1.0f) * n1;
  uvec2 i = min(uvec2(x), uvec2(OT_GGX_ENERGY_N - 2));
  vec2 f = x - vec2(i);
  uint row = base + i.y * uint(OT_GGX_ENERGY_N) + i.x;
  float a = mix(ggx_energy_at(row), ggx_energy_at(row + 1u), f.x);
  float b = mix(ggx_energy_at(row + uint(OT_GGX_ENERGY_N)), ggx_energy_at(row + uint(OT_GGX_ENERGY_N) + 1u), f.x);
  return mix(a, b, f.y);
}

float ggx_table_average(uint base, float alpha) {
  float x = clamp(alpha, 0.0f, 1.0f) * float(OT_GGX_ENERGY_N - 1);
  uint i = min(uint(x), uint(OT_GGX_ENERGY_N - 2));
  uint at = base + uint(OT_GGX_ENERGY_N * OT_GGX_ENERGY_N);
  return mix(ggx_energy_at(at + i), ggx_energy_at(at + i + 1u), x - float(i));
}

float ggx_energy_albedo(float mu, float alpha) { return ggx_table_albedo(0u, mu, alpha); }
float ggx_energy_average(float alpha) { return ggx_table_average(0u, alpha); }

// The directional albedo of a GGX lobe with Schlick's F of f0 on the half vector, seen at
// cos mu: f0 E + (1 - f0) E5; a delta lobe (alpha below OT_GGX_DELTA_ALPHA) reflects F(mu).
float ggx_schlick_albedo(float f0, float mu, float alpha) {
  if (alpha < OT_GGX_DELTA_ALPHA) return fresnel_schlick(f0, mu);
  return f0 * ggx_energy_albedo(mu, alpha) + (1.0f - f0) * ggx_table_albedo(uint(OT_GGX_ENERGY_E5), mu, alpha);
}

// Its cosine-weighted average over directions (Schlick's own average f0 + (1 - f0) / 21 for a delta).
float ggx_schlick_average(float f0, float alpha) {
  if (alpha < OT_GGX_DELTA_ALPHA) return f0 + (1.0f - f0) / 21.0f;
  return f0 * ggx_energy_average(alpha) + (1.0f - f0) * ggx_table_average(uint(OT_GGX_ENERGY_E5), alpha);
}

// Kulla and Conty 2017: f cos_i of the energy single scattering loses on a GGX metal of
// Schlick F0 f0, (1 - E(mu_o)) (1 - E(mu_i)) / (pi (1 - E_avg)) F_ms cos_i, with F_ms =
// F_avg^2 E_avg / (1 - F_avg (1 - E_avg)) and F_avg = f0 + (1 - f0) / 21 (Schlick's mean).
// A white metal then reflects all it receives.
vec3 ggx_multiple_scattering(vec3 f0, float cos_o, float cos_i, float alpha) {
  float e_avg = ggx_energy_average(alpha);
  if (1.0f - e_avg < 1e-5f) return vec3(0.0f);
  vec3 f_avg = f0 + (vec3(1.0f) - f0) / 21.0f;
  vec3 f_ms = f_avg * f_avg * e_avg / (vec3(1.0f) - f_avg * (1.0f - e_avg));
  float e = (1.0f - ggx_energy_albedo(cos_o, alpha)) * (1.0f - ggx_energy_albedo(cos_i, alpha));
  return f_ms * (e * OT_INV_PI * cos_i / (1.0f - e_avg));
}

// What the base's specular layer reflects of the light from a direction at cosine c to the
// normal: from outside, the directional albedo of its GGX lobe with Schlick's F on the half
// vector (ggx_schlick_albedo); from inside (eta < 1, transmission), Schlick's F of the
// transmitted cosine, which knows total internal reflection. pbr_specular_average is its
// cosine-weighted mean over directions.
float pbr_specular_albedo(PbrFrame fr, float c, float alpha) {
  if (fr.eta < 1.0f) return fresnel_schlick_dielectric(c, fr.eta);
  return ggx_schlick_albedo(f0_from_ior(fr.eta), c, alpha);
}

float pbr_specular_average(PbrFrame fr, float alpha) {
  float f0 = f0_from_ior(fr.eta);
  return fr.eta < 1.0f ? f0 + (1.0f - f0) / 21.0f : ggx_schlick_average(f0, alpha);
}

// Selection probabilities of the lobes (specular reflection, diffuse, transmission, coat),
// summing to 1, from wo alone. The floors keep every lobe that can contribute selectable.
vec4 pbr_lobe_probabilities(PbrParams m, PbrFrame fr, vec3 wo) {
  float fd = max(fresnel_schlick_dielectric(fr.cos_o, fr.eta), 0.05f);
  float fm = max(luminance(fresnel_schlick_rgb(m.base_color, fr.cos_o)), 0.05f);
  float coat = fr.coat ? m.clearcoat * fresnel_schlick(0.04f, dot(fr.nc, wo)) : 0.0f;
  float rest = 1.0f - coat;
  float alpha = pbr_alpha(m.roughness);
  float es = pbr_specular_albedo(fr, fr.cos_o, alpha);
  float body = (1.0f - m.metallic) * max(1.0f - es, 0.05f) * luminance(m.base_color);
  float ms = alpha >= OT_GGX_DELTA_ALPHA ? m.metallic * (1.0f - ggx_energy_albedo(fr.cos_o, alpha)) : 0.0f;
  vec4 w = vec4(rest * (m.metallic * fm + (1.0f - m.metallic) * fd),
                rest * (body * (1.0f - m.transmission) + ms * luminance(m.base_color)), rest * body * m.transmission,
                coat);
  float sum = w.x + w.y + w.z + w.w;
  return sum > 0.0f ? w / sum : vec4(1.0f, 0.0f, 0.0f, 0.0f);
}

// The specular colour of the base on the half vector: mix of Schlick's dielectric (scalar)
// and metal (base colour) Fresnel.
vec3 pbr_base_fresnel(PbrParams m, float eta, float cos_oh) {
  float fd = fresnel_schlick_dielectric(cos_oh, eta);
  return mix(vec3(fd), fresnel_schlick_rgb(m.base_color, cos_oh), m.metallic);
}

// f cos_i of a GGX reflection lobe without Fresnel, in a frame with normal nn.
float ggx_reflection(vec3 nn, vec3 wo, vec3 wi, vec3 h, float alpha) {
  float co = dot(nn, wo);
  float ci = dot(nn, wi);
  if (co <= 0.0f || ci <= 0.0f) return 0.0f;
  return ggx_d(dot(nn, h), alpha) * ggx_g2(co, ci, alpha) / (4.0f * co);
}

float ggx_reflection_pdf(vec3 nn, vec3 wo, vec3 wi, vec3 h, float alpha) {
  float co = dot(nn, wo);
  if (co <= 0.0f || dot(nn, wi) <= 0.0f) return 0.0f;
  float cos_oh = dot(wo, h);
  if (cos_oh <= 0.0f) return 0.0f;
  return ggx_g1(co, alpha) * ggx_d(dot(nn, h), alpha) / (4.0f * co);
}

// The generalised half vector of a refraction from wo (on n's side) into wi (below), on
// n's side; vec3(0) when the pair cannot come from one microfacet.
vec3 refraction_half_vector(vec3 n, vec3 wo, vec3 wi, float eta) {
  vec3 h = wo + eta * wi;
  float len = length(h);
  if (len < 1e-7f) return vec3(0.0f);
  h = h / len;
  if (dot(h, n) < 0.0f) h = -h;
  if (dot(wo, h) <= 0.0f || dot(wi, h) >= 0.0f) return vec3(0.0f);
  return h;
}

// f cos_i of the rough transmission lobe without its tint, and its density (Walter 2007).
vec2 ggx_transmission(PbrFrame fr, vec3 wo, vec3 wi, float alpha) {
  float ci = dot(fr.n, wi);
  if (ci >= 0.0f) return vec2(0.0f);
  vec3 h = refraction_half_vector(fr.n, wo, wi, fr.eta);
  if (h == vec3(0.0f)) return vec2(0.0f);
  float cos_oh = dot(wo, h);
  float cos_ih = dot(wi, h);
  float denom = cos_ih + cos_oh / fr.eta;
  denom = denom * denom;
  if (denom < 1e-12f) return vec2(0.0f);
  float d = ggx_d(dot(fr.n, h), alpha);
  float t = 1.0f - fresnel_schlick_dielectric(cos_oh, fr.eta);
  float f = t * d * ggx_g2(fr.cos_o, -ci, alpha) * abs(cos_ih * cos_oh) / (fr.cos_o * denom);
  // The visible-normal density of h times the Jacobian |wi.h| / denom of the refraction.
  float pdf = ggx_g1(fr.cos_o, alpha) * cos_oh * d / fr.cos_o * abs(cos_ih) / denom;
  return vec2(f / (fr.eta * fr.eta), pdf);
}

// The coat's share of what passes to the material beneath.
float pbr_coat_attenuation(PbrParams m, PbrFrame fr, float cos_oh) {
  return fr.coat ? 1.0f - m.clearcoat * fresnel_schlick(0.04f, cos_oh) : 1.0f;
}

// The share of the Lambertian base under the specular layer: (1 - E_s(cos_o)) (1 - E_s(cos_i)),
// E_s what the specular layer reflects (pbr_specular_albedo), normalised by 1 - E_s_avg, so
// that the base reflects exactly 1 - E_s(cos_o) of what arrives from wo, symmetrically in wo
// and wi: a white dielectric reflects all it receives at every roughness. Appendix B's
// (1 - F(wo.h)) instead creates energy at grazing angles (a white dielectric would reflect
// up to 1.8 times what it receives); 1 - F(cos) in place of 1 - E_s(cos) loses it on rough
// surfaces, whose specular lobe reflects far less than F(cos) at grazing angles (roughness 1
// at cos_o 0.1: F 0.61, E_s 0.04).
float pbr_diffuse_weight(PbrFrame fr, float cos_i, float alpha) {
  return (1.0f - pbr_specular_albedo(fr, fr.cos_o, alpha)) * (1.0f - pbr_specular_albedo(fr, cos_i, alpha)) /
         (1.0f - pbr_specular_average(fr, alpha));
}

// f cos_i of the non-delta lobes.
vec3 pbr_eval(PbrParams m, vec3 n_out, vec3 wo, vec3 wi) {
  PbrFrame fr = pbr_frame(m, n_out, wo);
  if (fr.cos_o < 1e-7f) return vec3(0.0f);
  float alpha = pbr_alpha(m.roughness);
  float ci = dot(fr.n, wi);
  vec3 f = vec3(0.0f);
  vec3 h = normalize(wo + wi);
  if (ci > 0.0f) {
    float cos_oh = max(dot(wo, h), 0.0f);
    if (alpha >= OT_GGX_DELTA_ALPHA) {
      f += pbr_base_fresnel(m, fr.eta, cos_oh) * ggx_reflection(fr.n, wo, wi, h, alpha);
      f += m.metallic * ggx_multiple_scattering(m.base_color, fr.cos_o, ci, alpha);
    }
    f += (1.0f - m.metallic) * (1.0f - m.transmission) * pbr_diffuse_weight(fr, ci, alpha) * OT_INV_PI * ci *
         m.base_color;
    f *= pbr_coat_attenuation(m, fr, cos_oh);
  } else if (ci < 0.0f && alpha >= OT_GGX_DELTA_ALPHA && m.transmission > 0.0f) {
    f = (1.0f - m.metallic) * m.transmission * ggx_transmission(fr, wo, wi, alpha).x * m.base_color;
    f *= pbr_coat_attenuation(m, fr, dot(fr.nc, wo));
  }
  float alpha_c = pbr_alpha(m.clearcoat_roughness);
  if (fr.coat && alpha_c >= OT_GGX_DELTA_ALPHA && dot(wo + wi, wo + wi) > 1e-12f) {
    f += m.clearcoat * fresnel_schlick(0.04f, dot(wo, h)) * ggx_reflection(fr.nc, wo, wi, h, alpha_c);
  }
  return f;
}

// Solid-angle density of pbr_sample's non-delta lobes at wi.
float pbr_pdf(PbrParams m, vec3 n_out, vec3 wo, vec3 wi) {
  PbrFrame fr = pbr_frame(m, n_out, wo);
  if (fr.cos_o < 1e-7f) return 0.0f;
  vec4 p = pbr_lobe_probabilities(m, fr, wo);
  float alpha = pbr_alpha(m.roughness);
  float ci = dot(fr.n, wi);
  float pdf = 0.0f;
  vec3 h = normalize(wo + wi);
  if (ci > 0.0f) {
    pdf += p.y * ci * OT_INV_PI;
    if (alpha >= OT_GGX_DELTA_ALPHA) pdf += p.x * ggx_reflection_pdf(fr.n, wo, wi, h, alpha);
  } else if (ci < 0.0f && alpha >= OT_GGX_DELTA_ALPHA && p.z > 0.0f) {
    pdf += p.z * ggx_transmission(fr, wo, wi, alpha).y;
  }
  float alpha_c = pbr_alpha(m.clearcoat_roughness);
  if (p.w > 0.0f && alpha_c >= OT_GGX_DELTA_ALPHA && dot(wo + wi, wo + wi) > 1e-12f) {
    pdf += p.w * ggx_reflection_pdf(fr.nc, wo, wi, h, alpha_c);
  }
  return pdf;
}

// wo mirrored about a (micro) normal h.
vec3 reflect_about(vec3 wo, vec3 h) { return 2.0f * dot(wo, h) * h - wo; }

// wo refracted through a (micro) normal h on wo's side; vec3(0) under total internal
// reflection. eta = n_other / n_wo.
vec3 refract_through(vec3 wo, vec3 h, float eta) {
  float cos_oh = dot(wo, h);
  float sin2_t = (1.0f - cos_oh * cos_oh) / (eta * eta);
  if (sin2_t >= 1.0f) return vec3(0.0f);
  float cos_t = sqrt(1.0f - sin2_t);
  return normalize(-wo / eta + (cos_oh / eta - cos_t) * h);
}

// A sampled delta lobe: the weight is its f cos / selection probability.
BsdfSample pbr_delta_sample(vec3 wi, vec3 value, float prob) {
  bool ok = prob > 0.0f && wi != vec3(0.0f);
  return BsdfSample(wi, ok ? value / prob : vec3(0.0f), ok ? prob : 0.0f, true);
}

BsdfSample pbr_failed_sample() { return BsdfSample(vec3(0.0f, 0.0f, 1.0f), vec3(0.0f), 0.0f, false); }

// u.x picks the lobe, u.yz sample it.
BsdfSample pbr_sample(PbrParams m, vec3 n_out, vec3 wo, vec3 u) {
  PbrFrame fr = pbr_frame(m, n_out, wo);
  if (fr.cos_o < 1e-7f) return pbr_failed_sample();
  vec4 p = pbr_lobe_probabilities(m, fr, wo);
  float alpha = pbr_alpha(m.roughness);
  float alpha_c = pbr_alpha(m.clearcoat_roughness);
  vec3 wo_l = vec3(dot(wo, frame_tangent(fr.n)), dot(wo, frame_bitangent(fr.n)), fr.cos_o);
  vec2 v = vec2(u.y, u.z);
  vec3 wi;
  if (u.x < p.x) {  // specular reflection of the base
    if (alpha < OT_GGX_DELTA_ALPHA) {
      wi = reflect_about(wo, fr.n);
      return pbr_delta_sample(wi, pbr_base_fresnel(m, fr.eta, fr.cos_o) * pbr_coat_attenuation(m, fr, fr.cos_o), p.x);
    }
    wi = reflect_about(wo, local_to_world(ggx_sample_vndf(wo_l, alpha, v), fr.n));
    if (dot(wi, fr.n) <= 0.0f) return pbr_failed_sample();  // below the surface: outside this lobe
  } else if (u.x < p.x + p.y) {  // diffuse, and the metal's multiple scattering
    wi = local_to_world(sample_cosine_hemisphere(v), fr.n);
  } else if (u.x < p.x + p.y + p.z) {  // transmission
    vec3 h = alpha < OT_GGX_DELTA_ALPHA ? fr.n : local_to_world(ggx_sample_vndf(wo_l, alpha, v), fr.n);
    wi = refract_through(wo, h, fr.eta);
    if (wi == vec3(0.0f) || dot(wi, fr.n) >= 0.0f) return pbr_failed_sample();
    if (alpha < OT_GGX_DELTA_ALPHA) {
      float t = 1.0f - fresnel_schlick_dielectric(fr.cos_o, fr.eta);
      vec3 value = (1.0f - m.metallic) * m.transmission * t / (fr.eta * fr.eta) * m.base_color;
      return pbr_delta_sample(wi, value * pbr_coat_attenuation(m, fr, dot(fr.nc, wo)), p.z);
    }
  } else {  // clear coat
    float co = dot(fr.nc, wo);
    if (alpha_c < OT_GGX_DELTA_ALPHA) {
      wi = reflect_about(wo, fr.nc);
      return pbr_delta_sample(wi, vec3(m.clearcoat * fresnel_schlick(0.04f, co)), p.w);
    }
    vec3 wc = vec3(dot(wo, frame_tangent(fr.nc)), dot(wo, frame_bitangent(fr.nc)), co);
    wi = reflect_about(wo, local_to_world(ggx_sample_vndf(wc, alpha_c, v), fr.nc));
    if (dot(wi, fr.nc) <= 0.0f) return pbr_failed_sample();
  }
  float pdf = pbr_pdf(m, n_out, wo, wi);
  if (!(pdf > 0.0f)) return pbr_failed_sample();
  return BsdfSample(wi, pbr_eval(m, n_out, wo, wi) / pdf, pdf, false);
}
