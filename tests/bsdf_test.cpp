// bsdf.glsl: exact Fresnel, Snell's law, total internal reflection, energy conservation.
#include <gtest/gtest.h>

#include "shaders/kernels.h"

namespace ot::glsl {
namespace {

Functions f;
using BsdfSample = Functions::BsdfSample;

TEST(Bsdf, FresnelAtNormalIncidence) {
  for (float eta : {1.33f, 1.5f, 2.4f}) {
    float r0 = (eta - 1.0f) / (eta + 1.0f);
    EXPECT_NEAR(f.fresnel_dielectric(1.0f, eta), r0 * r0, 1e-6f);
    EXPECT_NEAR(f.fresnel_dielectric(-1.0f, eta), r0 * r0, 1e-6f);  // from inside
  }
}

TEST(Bsdf, FresnelGrazingAndTotalInternalReflection) {
  EXPECT_NEAR(f.fresnel_dielectric(1e-6f, 1.5f), 1.0f, 1e-4f);
  // From inside glass (cos_i < 0), beyond the critical angle asin(1/1.5) = 41.8 degrees.
  float beyond = std::cos(glm::radians(45.0f)), within = std::cos(glm::radians(40.0f));
  EXPECT_EQ(f.fresnel_dielectric(-beyond, 1.5f), 1.0f);
  EXPECT_LT(f.fresnel_dielectric(-within, 1.5f), 1.0f);
}

// Against the textbook forms of the s- and p-polarised reflectances (in double), and at
// Brewster's angle, where the p-polarised part vanishes.
TEST(Bsdf, FresnelMatchesTheTextbookReflectances) {
  const double eta = 1.5;
  const auto textbook = [eta](double deg) {
    double ci = std::cos(deg * M_PI / 180.0), st = std::sin(deg * M_PI / 180.0) / eta, ct = std::sqrt(1.0 - st * st);
    double rs = (ci - eta * ct) / (ci + eta * ct), rp = (ct - eta * ci) / (ct + eta * ci);
    return std::pair{0.5 * (rs * rs + rp * rp), 0.5 * rs * rs};
  };
  for (double deg : {20.0, 45.0, 70.0, 85.0}) {
    EXPECT_NEAR(f.fresnel_dielectric(static_cast<float>(std::cos(deg * M_PI / 180.0)), 1.5f), textbook(deg).first, 2e-6)
        << deg;
  }
  EXPECT_NEAR(textbook(45.0).first, 0.0502, 1e-4);
  const double brewster = std::atan(eta) * 180.0 / M_PI;  // 56.3 degrees
  EXPECT_NEAR(f.fresnel_dielectric(static_cast<float>(std::cos(std::atan(eta))), 1.5f), textbook(brewster).second,
              2e-6);
}

TEST(Bsdf, FresnelIsReciprocal) {
  // The same pair of directions seen from either side reflects the same fraction.
  for (float deg = 0.0f; deg < 89.0f; deg += 7.0f) {
    float cos_i = std::cos(glm::radians(deg)), eta = 1.5f;
    float sin_t = std::sin(glm::radians(deg)) / eta, cos_t = std::sqrt(1.0f - sin_t * sin_t);
    EXPECT_NEAR(f.fresnel_dielectric(cos_i, eta), f.fresnel_dielectric(-cos_t, eta), 1e-5f) << deg;
  }
}

TEST(Bsdf, GlassFollowsSnellAndFresnel) {
  const vec3 n(0, 0, 1);
  for (float deg = 5.0f; deg < 85.0f; deg += 10.0f) {
    vec3 wo(std::sin(glm::radians(deg)), 0.0f, std::cos(glm::radians(deg)));
    float fr = f.fresnel_dielectric(wo.z, 1.5f);
    BsdfSample refl = f.sample_glass(vec3(1.0f), 1.5f, n, wo, 0.5f * fr);
    EXPECT_TRUE(refl.specular);
    EXPECT_NEAR(refl.wi.x, -wo.x, 1e-5f);
    EXPECT_NEAR(refl.wi.z, wo.z, 1e-5f);
    EXPECT_NEAR(refl.pdf, fr, 1e-6f);
    BsdfSample refr = f.sample_glass(vec3(0.5f, 1.0f, 1.0f), 1.5f, n, wo, 0.5f + 0.5f * fr);
    EXPECT_LT(refr.wi.z, 0.0f);
    EXPECT_NEAR(glm::length(refr.wi), 1.0f, 1e-5f);
    EXPECT_NEAR(-refr.wi.x, wo.x / 1.5f, 1e-5f);  // sin(theta_t) = sin(theta_i) / eta
    EXPECT_NEAR(refr.pdf, 1.0f - fr, 1e-6f);
    EXPECT_NEAR(refr.weight.x, 0.5f / 2.25f, 1e-6f);  // tint, radiance divided by eta^2 on entering
    // The reverse path, from inside along refr.wi, leaves along wo with the inverse
    // radiance factor, so entering and leaving together are neutral.
    BsdfSample out = f.sample_glass(vec3(1.0f), 1.5f, n, refr.wi, 0.999999f);
    EXPECT_GT(out.wi.z, 0.0f);
    EXPECT_NEAR(out.wi.x, wo.x, 1e-5f);
    EXPECT_NEAR(out.weight.x, 2.25f, 1e-4f);
  }
}

TEST(Bsdf, GlassTotalInternalReflectionAlwaysReflects) {
  const vec3 n_out(0, 0, 1);
  vec3 wo(std::sin(glm::radians(60.0f)), 0.0f, -std::cos(glm::radians(60.0f)));  // inside, steep
  for (float u : {0.0f, 0.5f, 0.999f}) {
    BsdfSample s = f.sample_glass(vec3(1.0f), 1.5f, n_out, wo, u);
    EXPECT_LT(s.wi.z, 0.0f);  // stays inside
    EXPECT_EQ(s.weight, vec3(1.0f));
  }
}

TEST(Bsdf, DiffuseWeightIsAlbedoAndDensityIsCosine) {
  uint state = f.rng_init(5u, 5u, 5u);
  const vec3 n = glm::normalize(vec3(0.3f, -0.5f, 0.8f)), albedo(0.2f, 0.5f, 0.9f);
  for (int i = 0; i < 1000; ++i) {
    BsdfSample s = f.sample_diffuse(albedo, n, f.rng_next2(state));
    EXPECT_GE(glm::dot(s.wi, n), 0.0f);
    EXPECT_NEAR(s.pdf, glm::dot(s.wi, n) / OT_PI, 1e-5f);
    if (s.pdf > 0.0f) {
      EXPECT_EQ(s.weight, albedo);
    }
    EXPECT_FALSE(s.specular);
  }
}

TEST(Bsdf, MirrorReflects) {
  vec3 n(0, 1, 0), wo = glm::normalize(vec3(1, 2, 3));
  BsdfSample s = f.sample_mirror(vec3(0.9f), n, wo);
  EXPECT_NEAR(s.wi.x, -wo.x, 1e-6f);
  EXPECT_NEAR(s.wi.y, wo.y, 1e-6f);
  EXPECT_NEAR(s.wi.z, -wo.z, 1e-6f);
  EXPECT_TRUE(s.specular);
}

}  // namespace
}  // namespace ot::glsl
