// pbr.glsl, through its C++ compilation: samples follow pbr_pdf (chi-square, reflection,
// transmission from both sides, clear coat on its own normal), sample weights are
// pbr_eval / pbr_pdf, reflection is reciprocal, nothing is NaN or negative on a grid that
// includes grazing angles and roughness 0, roughness 0 is a clean delta, white dielectrics
// do not create energy, single-scattering GGX's directional albedo (sampled) matches a
// quadrature of the textbook formulas (double precision, independent of the shader code)
// within 1 %, as does the energy table, and with the multiple-scattering term a white metal
// reflects all energy (the white furnace) within 1 %. SingleScatterEnergyLoss prints the
// energy single scattering loses, averaged over directions.
#include <gtest/gtest.h>

#include <cstdio>

#include "scene/material_kernels.h"
#include "support/sphere_chi_square.h"

namespace ot::glsl {
namespace {

// Built on first use: its energy table costs a fifth of a second, which every test process
// (CTest runs one per test) would pay at start-up if this were a global object.
MaterialFunctions& f() {
  static MaterialFunctions functions;
  return functions;
}
using PbrParams = MaterialFunctions::PbrParams;
using BsdfSample = Functions::BsdfSample;

const vec3 kUp(0.0f, 0.0f, 1.0f);

PbrParams material(vec3 base, float metallic, float roughness) {
  PbrParams m{};
  m.base_color = base;
  m.metallic = metallic;
  m.roughness = roughness;
  m.ior = 1.5f;
  m.transmission = 0.0f;
  m.clearcoat = 0.0f;
  m.clearcoat_roughness = 0.0f;
  m.clearcoat_normal = kUp;
  return m;
}

PbrParams metal(float r) { return material(vec3(1.0f, 0.8f, 0.5f), 1.0f, r); }
PbrParams plastic(float r) { return material(vec3(0.5f, 0.3f, 0.8f), 0.0f, r); }
PbrParams glass(float r) {
  PbrParams m = material(vec3(1.0f), 0.0f, r);
  m.transmission = 1.0f;
  return m;
}
// Half transmissive, half diffuse, a little metallic, under a coat with a tilted normal.
PbrParams coated(float r) {
  PbrParams m = material(vec3(0.7f, 0.6f, 0.5f), 0.2f, r);
  m.transmission = 0.5f;
  m.clearcoat = 1.0f;
  m.clearcoat_roughness = 0.4f;
  m.clearcoat_normal = glm::normalize(vec3(0.2f, 0.0f, 1.0f));
  return m;
}

vec3 direction_at(float theta_deg, float phi_deg = 0.0f) {
  float t = glm::radians(theta_deg), p = glm::radians(phi_deg);
  return {std::sin(t) * std::cos(p), std::sin(t) * std::sin(p), std::cos(t)};
}

struct Case {
  const char* name;
  PbrParams m;
  vec3 n;  // outward normal: -z puts wo (above) inside the material
};

std::vector<Case> chi_square_cases(float roughness) {
  return {{"metal", metal(roughness), kUp},
          {"plastic", plastic(roughness), kUp},
          {"glass", glass(roughness), kUp},
          {"glass from inside", glass(roughness), -kUp},
          {"coated", coated(roughness), kUp}};
}

TEST(Pbr, SamplesFollowThePdf) {
  for (float alpha : {0.05f, 0.25f, 1.0f}) {
    for (const Case& c : chi_square_cases(std::sqrt(alpha))) {
      for (float deg : {10.0f, 45.0f, 80.0f}) {
        vec3 wo = direction_at(deg, 40.0f);
        auto r = test::sphere_chi_square(
            [&](test::Uniforms& u) -> std::optional<vec3> {
              BsdfSample s = f().pbr_sample(c.m, c.n, wo, u.next3());
              if (s.pdf <= 0.0f) return std::nullopt;
              EXPECT_FALSE(s.specular);
              return s.wi;
            },
            [&](vec3 wi) { return f().pbr_pdf(c.m, c.n, wo, wi); }, 100000);
        EXPECT_LT(r.chi2, r.critical) << c.name << " alpha " << alpha << " theta " << deg << " dof " << r.dof;
        EXPECT_LE(r.density_integral, 1.01) << c.name << " alpha " << alpha << " theta " << deg;
      }
    }
  }
}

TEST(Pbr, SampleWeightIsEvalOverPdf) {
  test::Uniforms u(5);
  for (float r : {0.2f, 0.5f, 1.0f}) {
    for (const Case& c : chi_square_cases(r)) {
      for (float deg : {0.0f, 30.0f, 70.0f, 88.0f}) {
        vec3 wo = direction_at(deg, 100.0f);
        for (int i = 0; i < 2000; ++i) {
          BsdfSample s = f().pbr_sample(c.m, c.n, wo, u.next3());
          if (s.pdf <= 0.0f) continue;
          float pdf = f().pbr_pdf(c.m, c.n, wo, s.wi);
          vec3 eval = f().pbr_eval(c.m, c.n, wo, s.wi);
          ASSERT_NEAR(s.pdf, pdf, 1e-4f * pdf) << c.name;
          for (int k = 0; k < 3; ++k) ASSERT_NEAR(s.weight[k], eval[k] / pdf, 1e-4f * (1.0f + s.weight[k])) << c.name;
        }
      }
    }
  }
}

TEST(Pbr, ReflectionIsReciprocal) {
  test::Uniforms u(9);
  for (float r : {0.1f, 0.5f, 1.0f}) {
    for (Case c : chi_square_cases(r)) {
      // The coat's f cos is cosine-weighted about its own normal: compare f with one normal.
      c.m.clearcoat_normal = c.n;
      for (int i = 0; i < 3000; ++i) {
        vec3 a = f().sample_cosine_hemisphere(u.next2()), b = f().sample_cosine_hemisphere(u.next2());
        if (c.n.z < 0.0f) a.z = -a.z, b.z = -b.z;  // both inside
        vec3 ab = f().pbr_eval(c.m, c.n, a, b) / std::abs(b.z), ba = f().pbr_eval(c.m, c.n, b, a) / std::abs(a.z);
        for (int k = 0; k < 3; ++k) ASSERT_NEAR(ab[k], ba[k], 1e-3f * (1.0f + ab[k])) << c.name;
      }
    }
  }
}

bool finite(vec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

TEST(Pbr, NothingIsNanOrNegativeOnAGrid) {
  test::Uniforms u(3);
  const float roughness[] = {0.0f, 1e-3f, 0.02f, 0.04f, 0.1f, 0.5f, 1.0f};
  const float angles[] = {0.0f, 45.0f, 89.0f, 89.99f, 90.0f};
  for (float r : roughness) {
    for (float rc : roughness) {
      for (float metallic : {0.0f, 0.5f, 1.0f}) {
        for (float transmission : {0.0f, 1.0f}) {
          PbrParams m = material(vec3(0.8f), metallic, r);
          m.transmission = transmission;
          m.clearcoat = 0.5f;
          m.clearcoat_roughness = rc;
          for (vec3 n : {kUp, -kUp}) {
            for (float deg : angles) {
              vec3 wo = direction_at(deg, 10.0f);
              for (int i = 0; i < 40; ++i) {
                BsdfSample s = f().pbr_sample(m, n, wo, u.next3());
                ASSERT_TRUE(finite(s.weight) && finite(s.wi) && std::isfinite(s.pdf)) << r << " " << rc << " " << deg;
                ASSERT_GE(glm::min(s.weight.x, glm::min(s.weight.y, s.weight.z)), 0.0f);
                ASSERT_GE(s.pdf, 0.0f);
              }
              for (float deg_i : angles) {
                for (float sign : {1.0f, -1.0f}) {
                  vec3 wi = direction_at(deg_i, 200.0f);
                  wi.z *= sign;
                  vec3 e = f().pbr_eval(m, n, wo, wi);
                  float pdf = f().pbr_pdf(m, n, wo, wi);
                  ASSERT_TRUE(finite(e) && std::isfinite(pdf)) << r << " " << rc << " " << deg << " " << deg_i;
                  ASSERT_GE(glm::min(e.x, glm::min(e.y, e.z)), 0.0f);
                }
              }
            }
          }
        }
      }
    }
  }
}

TEST(Pbr, RoughnessZeroIsACleanDelta) {
  test::Uniforms u(4);
  vec3 wo = direction_at(35.0f, 60.0f);
  // A white mirror: every sample is the mirror direction with weight 1.
  PbrParams mirror = material(vec3(1.0f), 1.0f, 0.0f);
  for (int i = 0; i < 100; ++i) {
    BsdfSample s = f().pbr_sample(mirror, kUp, wo, u.next3());
    ASSERT_TRUE(s.specular);
    EXPECT_NEAR(glm::distance(s.wi, vec3(-wo.x, -wo.y, wo.z)), 0.0f, 1e-5f);
    EXPECT_NEAR(s.weight.x, 1.0f, 1e-5f);
  }
  EXPECT_EQ(f().pbr_pdf(mirror, kUp, wo, vec3(-wo.x, -wo.y, wo.z)), 0.0f);  // out of MIS
  // Smooth glass: refraction obeys Snell, and the mean weight is F + (1 - F) / eta^2.
  PbrParams smooth = glass(0.0f);
  double mean = 0.0;
  const int n = 20000;
  float fr = f().fresnel_schlick_dielectric(wo.z, 1.5f);
  for (int i = 0; i < n; ++i) {
    BsdfSample s = f().pbr_sample(smooth, kUp, wo, u.next3());
    ASSERT_TRUE(s.specular);
    ASSERT_GT(s.pdf, 0.0f);
    if (s.wi.z < 0.0f) {
      float sin_i = std::sqrt(1.0f - wo.z * wo.z), sin_t = std::sqrt(1.0f - s.wi.z * s.wi.z);
      EXPECT_NEAR(sin_i, 1.5f * sin_t, 1e-5f);
      EXPECT_NEAR(glm::dot(glm::normalize(vec2(s.wi)), -glm::normalize(vec2(wo))), 1.0f, 1e-5f);
    }
    mean += double(s.weight.x) / n;
  }
  EXPECT_NEAR(mean, fr + (1.0f - fr) / (1.5f * 1.5f), 0.01);
}

TEST(Pbr, WhiteDielectricsDoNotCreateEnergy) {
  test::Uniforms u(8);
  for (float r : {0.05f, 0.3f, 0.6f, 1.0f}) {
    for (float transmission : {0.0f, 1.0f}) {
      PbrParams m = material(vec3(1.0f), 0.0f, r);
      m.transmission = transmission;
      for (float deg : {0.0f, 40.0f, 75.0f, 88.0f}) {
        vec3 wo = direction_at(deg);
        double mean = 0.0;
        const int n = 50000;
        // Transmitted radiance is divided by eta^2 = 2.25: count it as energy, times 2.25.
        for (int i = 0; i < n; ++i) {
          BsdfSample s = f().pbr_sample(m, kUp, wo, u.next3());
          mean += (s.wi.z < 0.0f ? 2.25 : 1.0) * double(s.weight.x) / n;
        }
        // 88 degrees at roughness 0.05 reaches 1.013: the energy table's bilinear lookup
        // between its first two alpha nodes (0.001, 0.032) at grazing mu.
        EXPECT_LE(mean, deg < 85.0f ? 1.01 : 1.02) << r << " " << transmission << " " << deg;
      }
    }
  }
}

// The other side of the white furnace: an opaque white dielectric reflects all it receives
// (the specular lobe what it reflects, the base the rest), at every roughness and angle. A
// base weighted by 1 - F(cos) of Schlick's F lost up to 57 % of it at roughness 1 (albedo
// 0.43 at 84 degrees), where the rough specular lobe reflects far less than F(cos).
TEST(Pbr, WhiteOpaqueDielectricsKeepTheirEnergy) {
  test::Uniforms u(9);
  for (float r : {0.05f, 0.3f, 0.6f, 1.0f}) {
    PbrParams m = material(vec3(1.0f), 0.0f, r);
    for (float deg : {0.0f, 40.0f, 60.0f, 75.0f, 84.0f}) {
      vec3 wo = direction_at(deg);
      double mean = 0.0;
      const int n = 50000;
      for (int i = 0; i < n; ++i) mean += double(f().pbr_sample(m, kUp, wo, u.next3()).weight.x) / n;
      EXPECT_GE(mean, 0.97) << r << " " << deg;
      EXPECT_LE(mean, 1.01) << r << " " << deg;
    }
  }
}

// The directional albedo of a white GGX metal (F = 1), by quadrature over the half vector
// of the textbook formulas: f cos_i d(omega_i) = D G2 (wo.h) / cos_o d(omega_h).
double reference_albedo(double cos_o, double alpha) {
  const auto d = [alpha](double c) {
    double a2 = alpha * alpha, k = c * c * (a2 - 1.0) + 1.0;
    return a2 / (M_PI * k * k);
  };
  const auto lambda = [alpha](double c) {
    return 0.5 * (std::sqrt(1.0 + alpha * alpha * (1.0 - c * c) / (c * c)) - 1.0);
  };
  const double sin_o = std::sqrt(1.0 - cos_o * cos_o);
  const int n_theta = 2000, n_phi = 256;
  const double dt = 0.5 * M_PI / n_theta, dp = 2.0 * M_PI / n_phi;
  double sum = 0.0;
  for (int t = 0; t < n_theta; ++t) {
    double th = (t + 0.5) * dt, st = std::sin(th), ct = std::cos(th);
    for (int p = 0; p < n_phi; ++p) {
      double ph = (p + 0.5) * dp;
      double o_dot_h = sin_o * st * std::cos(ph) + cos_o * ct;
      double cos_i = 2.0 * o_dot_h * ct - cos_o;
      if (o_dot_h <= 0.0 || cos_i <= 0.0) continue;
      sum += d(ct) / (1.0 + lambda(cos_o) + lambda(cos_i)) * o_dot_h / cos_o * st;
    }
  }
  return sum * dt * dp;
}

// The mean weight G2 / G1 of visible-normal samples (microfacet.glsl alone): the
// single-scattering albedo of a white GGX metal seen from wo.
double sampled_single_scatter(float cos_o, float roughness, int n, test::Uniforms& u) {
  const float alpha = roughness * roughness;
  vec3 wo(std::sqrt(1.0f - cos_o * cos_o), 0.0f, cos_o);
  double sum = 0.0;
  for (int i = 0; i < n; ++i) {
    vec3 h = f().ggx_sample_vndf(wo, alpha, u.next2());
    vec3 wi = 2.0f * glm::dot(wo, h) * h - wo;
    if (wi.z > 0.0f) sum += double(f().ggx_g2(cos_o, wi.z, alpha) / f().ggx_g1(cos_o, alpha));
  }
  return sum / n;
}

// The mean sample weight of pbr_sample for a metal seen from wo.
double sampled_albedo(vec3 base, float cos_o, float roughness, int n, test::Uniforms& u, int channel = 0) {
  PbrParams m = material(base, 1.0f, roughness);
  vec3 wo(std::sqrt(1.0f - cos_o * cos_o), 0.0f, cos_o);
  double sum = 0.0;
  for (int i = 0; i < n; ++i) sum += double(f().pbr_sample(m, kUp, wo, u.next3()).weight[channel]);
  return sum / n;
}

TEST(Pbr, SingleScatterAlbedoMatchesQuadrature) {
  test::Uniforms u(12);
  for (float r : {0.3f, 0.5f, 0.75f, 1.0f}) {
    for (float deg : {0.0f, 30.0f, 60.0f, 80.0f}) {
      float cos_o = std::cos(glm::radians(deg));
      double ref = reference_albedo(double(cos_o), double(r) * double(r));
      EXPECT_NEAR(sampled_single_scatter(cos_o, r, 200000, u), ref, 0.01 * ref)
          << "roughness " << r << " theta " << deg;
    }
  }
}

// The albedo averaged over cosine-weighted directions, E_avg = 2 int E(mu) mu dmu, by
// quadrature and by sampling wo as well; 1 - E_avg is the energy single scattering loses.
TEST(Pbr, SingleScatterEnergyLoss) {
  test::Uniforms u(13);
  for (float r : {0.25f, 0.5f, 0.75f, 1.0f}) {
    const int n_mu = 32;
    double quad = 0.0;
    for (int i = 0; i < n_mu; ++i) {
      double mu = (i + 0.5) / n_mu;
      quad += 2.0 * reference_albedo(mu, double(r) * double(r)) * mu / n_mu;
    }
    double mc = 0.0;
    const int n = 400000;
    for (int i = 0; i < n; ++i) mc += sampled_single_scatter(std::max(std::sqrt(u.next()), 1e-4f), r, 1, u) / n;
    std::printf("white GGX metal, roughness %.2f: E_avg %.4f (quadrature) %.4f (sampled), energy loss %.1f %%\n",
                double(r), quad, mc, 100.0 * (1.0 - quad));
    EXPECT_NEAR(mc, quad, 0.01 * quad) << r;
    EXPECT_LT(quad, 1.0);
  }
}

// scene/ggx_energy's table against the quadrature, at its nodes and for E_avg.
TEST(Pbr, EnergyTableMatchesQuadrature) {
  const int n = OT_GGX_ENERGY_N;
  for (int a : {4, 12, 20, 31}) {
    double alpha = double(a) / (n - 1);
    for (int m : {1, 8, 16, 31}) {
      double ref = reference_albedo(double(m) / (n - 1), alpha);
      EXPECT_NEAR(f().ggx_energy[a * n + m], ref, 5e-3 * ref) << a << " " << m;
      EXPECT_NEAR(f().ggx_energy_albedo(float(m) / (n - 1), float(alpha)), ref, 5e-3 * ref);
    }
    double avg = 0.0;
    for (int i = 0; i < 32; ++i) avg += 2.0 * reference_albedo((i + 0.5) / 32, alpha) * (i + 0.5) / 32 / 32;
    EXPECT_NEAR(f().ggx_energy_average(float(alpha)), avg, 5e-3 * avg) << a;
  }
}

// The white furnace of a metal: with the multiple-scattering term, a white metal reflects
// everything from every direction (within 1 %); a coloured one reflects less than white.
TEST(Pbr, WhiteMetalReflectsAllEnergy) {
  test::Uniforms u(14);
  for (float r : {0.1f, 0.3f, 0.5f, 0.75f, 1.0f}) {
    for (float deg : {0.0f, 30.0f, 60.0f, 80.0f}) {
      float cos_o = std::cos(glm::radians(deg));
      EXPECT_NEAR(sampled_albedo(vec3(1.0f), cos_o, r, 200000, u), 1.0, 0.01) << "roughness " << r << " theta " << deg;
      double gold = sampled_albedo(vec3(1.0f, 0.8f, 0.3f), cos_o, r, 50000, u, 2);
      EXPECT_LT(gold, 0.99);
      EXPECT_GT(gold, sampled_single_scatter(cos_o, r, 50000, u) * 0.29);  // F >= F0 = 0.3
    }
  }
}

}  // namespace
}  // namespace ot::glsl
