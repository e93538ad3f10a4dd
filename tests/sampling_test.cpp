// sampling.glsl, through its C++ compilation: densities integrate to 1, and samples follow
// their densities (chi-square tests on equal-probability bins).
#include <gtest/gtest.h>

#include <functional>

#include "shaders/kernels.h"

namespace ot::glsl {
namespace {

Functions f;

// Chi-square statistic of counts in an n x n grid against the expected fractions.
double chi_square(const std::vector<double>& observed, const std::vector<double>& expected_fraction, double total) {
  double chi2 = 0.0;
  for (std::size_t i = 0; i < observed.size(); ++i) {
    double e = expected_fraction[i] * total;
    if (e > 0.0) chi2 += (observed[i] - e) * (observed[i] - e) / e;
  }
  return chi2;
}

// Samples mapped to the unit square must be uniform there: 10 x 10 bins, 99 degrees of
// freedom, rejected at p = 0.001 (critical value 148.2).
void expect_uniform_square(const std::function<vec2(vec2)>& to_square, int samples = 200000) {
  const int n = 10;
  std::vector<double> bins(n * n, 0.0), expected(n * n, 1.0 / (n * n));
  uint state = f.rng_init(7u, 3u, 0u);
  for (int i = 0; i < samples; ++i) {
    vec2 s = to_square(f.rng_next2(state));
    ASSERT_TRUE(s.x >= 0.0f && s.x <= 1.0f && s.y >= 0.0f && s.y <= 1.0f) << s.x << " " << s.y;
    int bx = std::min(n - 1, static_cast<int>(s.x * n)), by = std::min(n - 1, static_cast<int>(s.y * n));
    bins[by * n + bx] += 1.0;
  }
  EXPECT_LT(chi_square(bins, expected, samples), 148.2);
}

float azimuth01(vec3 d) { return (std::atan2(d.y, d.x) + OT_PI) / (2.0f * OT_PI); }

// Integral over the sphere of directions of pdf(cos theta), by the midpoint rule in
// (cos theta, phi); the densities here do not depend on phi.
double integrate_over_sphere(const std::function<double(double)>& pdf_of_cos) {
  const int n = 200000;
  double sum = 0.0;
  for (int i = 0; i < n; ++i) sum += pdf_of_cos(-1.0 + (i + 0.5) * 2.0 / n);
  return sum * (2.0 / n) * 2.0 * M_PI;
}

TEST(Sampling, CosineHemisphereIsCosineDistributed) {
  expect_uniform_square([](vec2 u) {
    vec3 d = f.sample_cosine_hemisphere(u);
    EXPECT_NEAR(glm::length(d), 1.0f, 1e-5f);
    EXPECT_GE(d.z, 0.0f);
    return vec2(std::min(1.0f, d.x * d.x + d.y * d.y), azimuth01(d));
  });
}

TEST(Sampling, CosineHemisphereDensityIntegratesToOne) {
  EXPECT_NEAR(integrate_over_sphere(
                  [](double c) { return static_cast<double>(f.pdf_cosine_hemisphere(static_cast<float>(c))); }),
              1.0, 1e-4);
}

TEST(Sampling, UniformSphere) {
  expect_uniform_square([](vec2 u) {
    vec3 d = f.sample_uniform_sphere(u);
    EXPECT_NEAR(glm::length(d), 1.0f, 1e-5f);
    return vec2(glm::clamp(0.5f * (d.z + 1.0f), 0.0f, 1.0f), azimuth01(d));
  });
  EXPECT_NEAR(integrate_over_sphere([](double) { return static_cast<double>(f.pdf_uniform_sphere()); }), 1.0, 1e-6);
}

TEST(Sampling, UniformCone) {
  for (float omc : {1.0f, 0.3f, 1e-3f, 1e-7f}) {
    expect_uniform_square([omc](vec2 u) {
      vec3 d = f.sample_uniform_cone(u, omc);
      double one_minus_cos = 1.0 - static_cast<double>(d.z);
      // For tiny cones 1 - z cancels; sin^2 / (1 + cos) does not.
      const double x = d.x, y = d.y, z = d.z, cone = omc;
      if (cone < 1e-3) one_minus_cos = (x * x + y * y) / (1.0 + z);
      return vec2(static_cast<float>(std::min(1.0, one_minus_cos / cone)), azimuth01(d));
    });
    double integral = integrate_over_sphere([omc](double c) {
      return 1.0 - c <= static_cast<double>(omc) ? static_cast<double>(f.pdf_uniform_cone(omc)) : 0.0;
    });
    if (omc >= 1e-3f) {
      EXPECT_NEAR(integral, 1.0, 2e-3) << omc;
    }
  }
}

TEST(Sampling, UniformTriangle) {
  // Counts in a grid over (b1, b2); cells cut by b1 + b2 = 1 expect half a cell.
  const int n = 10, samples = 200000;
  std::vector<double> bins(n * n, 0.0), expected(n * n, 0.0);
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x)
      expected[y * n + x] = x + y < n - 1 ? 2.0 / (n * n) : (x + y == n - 1 ? 1.0 / (n * n) : 0.0);
  }
  uint state = f.rng_init(11u, 5u, 0u);
  for (int i = 0; i < samples; ++i) {
    vec2 b = f.sample_uniform_triangle(f.rng_next2(state));
    ASSERT_GE(b.x, 0.0f);
    ASSERT_GE(b.y, 0.0f);
    ASSERT_LE(b.x + b.y, 1.0f + 1e-6f);
    bins[std::min(n - 1, int(b.y * n)) * n + std::min(n - 1, int(b.x * n))] += 1.0;
  }
  // 55 non-empty cells: 54 degrees of freedom, p = 0.001 critical value 92.8.
  EXPECT_LT(chi_square(bins, expected, samples), 92.8);
}

TEST(Sampling, FrameIsOrthonormal) {
  uint state = f.rng_init(1u, 2u, 3u);
  for (int i = 0; i < 10000; ++i) {
    vec3 n = f.sample_uniform_sphere(f.rng_next2(state));
    vec3 t = f.frame_tangent(n), b = f.frame_bitangent(n);
    EXPECT_NEAR(glm::dot(t, n), 0.0f, 1e-5f);
    EXPECT_NEAR(glm::dot(b, n), 0.0f, 1e-5f);
    EXPECT_NEAR(glm::dot(t, b), 0.0f, 1e-5f);
    EXPECT_NEAR(glm::length(t), 1.0f, 1e-5f);
    EXPECT_NEAR(glm::dot(glm::cross(t, b), n), 1.0f, 1e-5f);  // right-handed
  }
}

TEST(Sampling, PowerHeuristic) {
  EXPECT_FLOAT_EQ(f.power_heuristic(1.0f, 1.0f), 0.5f);
  EXPECT_FLOAT_EQ(f.power_heuristic(3.0f, 1.0f), 0.9f);
  EXPECT_FLOAT_EQ(f.power_heuristic(2.0f, 5.0f) + f.power_heuristic(5.0f, 2.0f), 1.0f);
  EXPECT_EQ(f.power_heuristic(0.0f, 0.0f), 0.0f);
}

}  // namespace
}  // namespace ot::glsl
