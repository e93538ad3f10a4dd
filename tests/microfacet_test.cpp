// microfacet.glsl, through its C++ compilation: GGX's D is normalised, Smith's G1 is the
// normalisation of the visible normals (a check of Lambda against D by quadrature), the
// height-correlated G2 lies between the separable and the min bounds, visible-normal
// samples follow their density (chi-square), and Schlick's Fresnel behaves at its ends,
// under total internal reflection, and from both sides of one refraction.
#include <gtest/gtest.h>

#include "scene/material_kernels.h"
#include "support/sphere_chi_square.h"

namespace ot::glsl {
namespace {

MicrofacetFunctions f;

const float kAlphas[] = {0.05f, 0.2f, 0.5f, 1.0f};

// The integral over the upper hemisphere of g(h), by the midpoint rule in (theta, phi);
// fine in theta near the pole, where D peaks for small alpha.
double integrate_hemisphere(const std::function<double(vec3)>& g, int n_theta = 4000, int n_phi = 64) {
  double sum = 0.0;
  const double dt = 0.5 * M_PI / n_theta, dp = 2.0 * M_PI / n_phi;
  for (int t = 0; t < n_theta; ++t) {
    double theta = (t + 0.5) * dt;
    for (int p = 0; p < n_phi; ++p) {
      double phi = (p + 0.5) * dp;
      vec3 h(static_cast<float>(std::sin(theta) * std::cos(phi)), static_cast<float>(std::sin(theta) * std::sin(phi)),
             static_cast<float>(std::cos(theta)));
      sum += g(h) * std::sin(theta);
    }
  }
  return sum * dt * dp;
}

vec3 direction_at(float theta_deg, float phi_deg = 0.0f) {
  float t = glm::radians(theta_deg), p = glm::radians(phi_deg);
  return {std::sin(t) * std::cos(p), std::sin(t) * std::sin(p), std::cos(t)};
}

TEST(Microfacet, DistributionIsNormalised) {
  for (float alpha : kAlphas) {
    double integral = integrate_hemisphere([alpha](vec3 h) { return f.ggx_d(h.z, alpha) * h.z; });
    EXPECT_NEAR(integral, 1.0, 2e-3) << alpha;
  }
}

// The visible microfacet area seen from wo is the macro surface's, times 1 / G1: the
// integral of max(0, wo.h) D(h) over h is wo.z / G1(wo), so the visible-normal density
// integrates to 1. This checks Lambda against D.
TEST(Microfacet, VisibleNormalDensityIntegratesToOne) {
  for (float alpha : kAlphas) {
    for (float deg : {0.0f, 30.0f, 60.0f, 80.0f, 89.0f}) {
      vec3 wo = direction_at(deg, 20.0f);
      double integral = integrate_hemisphere([&](vec3 h) { return f.ggx_pdf_vndf(wo, h, alpha); });
      EXPECT_NEAR(integral, 1.0, 3e-3) << "alpha " << alpha << " theta " << deg;
    }
  }
}

TEST(Microfacet, HeightCorrelatedMaskingLiesBetweenItsBounds) {
  for (float alpha : kAlphas) {
    for (float a = 5.0f; a < 90.0f; a += 10.0f) {
      for (float b = 5.0f; b < 90.0f; b += 10.0f) {
        float co = std::cos(glm::radians(a)), ci = std::cos(glm::radians(b));
        float g2 = f.ggx_g2(co, ci, alpha), g1o = f.ggx_g1(co, alpha), g1i = f.ggx_g1(ci, alpha);
        EXPECT_GE(g2, g1o * g1i - 1e-6f);
        EXPECT_LE(g2, std::min(g1o, g1i) + 1e-6f);
      }
    }
  }
  EXPECT_NEAR(f.ggx_g1(1.0f, 0.5f), 1.0f, 1e-6f);   // nothing masks a normal view
  EXPECT_NEAR(f.ggx_g1(1e-4f, 1.0f), 0.0f, 1e-3f);  // everything masks a grazing one
  EXPECT_TRUE(std::isfinite(f.ggx_g2(0.0f, 0.0f, 0.3f)));
}

TEST(Microfacet, VisibleNormalSamplesFollowTheirDensity) {
  for (float alpha : kAlphas) {
    for (float deg : {0.0f, 45.0f, 80.0f}) {
      vec3 wo = direction_at(deg, 30.0f);
      auto r = test::sphere_chi_square(
          [&](test::Uniforms& u) -> std::optional<vec3> { return f.ggx_sample_vndf(wo, alpha, u.next2()); },
          [&](vec3 h) { return f.ggx_pdf_vndf(wo, h, alpha); }, 200000);
      EXPECT_LT(r.chi2, r.critical) << "alpha " << alpha << " theta " << deg << " dof " << r.dof;
      EXPECT_NEAR(r.density_integral, 1.0, 5e-3);
    }
  }
}

TEST(Microfacet, SchlickAtItsEnds) {
  EXPECT_FLOAT_EQ(f.fresnel_schlick(0.04f, 1.0f), 0.04f);
  EXPECT_FLOAT_EQ(f.fresnel_schlick(0.04f, 0.0f), 1.0f);
  EXPECT_NEAR(f.f0_from_ior(1.5f), 0.04f, 1e-7f);
  EXPECT_NEAR(f.f0_from_ior(1.0f / 1.5f), 0.04f, 1e-7f);
  vec3 rgb = f.fresnel_schlick_rgb(vec3(1.0f, 0.5f, 0.0f), 1.0f);
  EXPECT_FLOAT_EQ(rgb.y, 0.5f);
  EXPECT_FLOAT_EQ(f.fresnel_schlick_rgb(vec3(0.2f), 0.0f).x, 1.0f);
}

TEST(Microfacet, DielectricSchlickAgreesOnBothSidesAndReflectsTotally) {
  const float ior = 1.5f;
  for (float deg = 0.0f; deg < 89.0f; deg += 6.0f) {
    float ci = std::cos(glm::radians(deg));
    float st = std::sin(glm::radians(deg)) / ior, ct = std::sqrt(1.0f - st * st);
    EXPECT_NEAR(f.fresnel_schlick_dielectric(ci, ior), f.fresnel_schlick_dielectric(ct, 1.0f / ior), 1e-5f) << deg;
    // Close to the exact Fresnel of bsdf.glsl (Schlick is within 0.04 up to 84 degrees).
    EXPECT_NEAR(f.fresnel_schlick_dielectric(ci, ior), f.fresnel_dielectric(ci, ior), 0.04f) << deg;
  }
  float beyond = std::cos(glm::radians(45.0f));  // the critical angle from inside is 41.8 degrees
  EXPECT_EQ(f.fresnel_schlick_dielectric(beyond, 1.0f / ior), 1.0f);
}

}  // namespace
}  // namespace ot::glsl
