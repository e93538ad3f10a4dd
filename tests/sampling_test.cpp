// sampling.glsl, through its C++ compilation: densities integrate to 1, and samples follow
// their densities (chi-square tests on equal-probability bins).
#include <gtest/gtest.h>

#include <algorithm>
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

// A spherical triangle given by three unit vertices, and its parts for the tests below.
struct SphTri {
  glm::dvec3 a, b, c;
};

// Girard's theorem in double precision: the area is the angle sum less pi.
double girard_area(const SphTri& t) {
  auto angle = [](glm::dvec3 at, glm::dvec3 p, glm::dvec3 q) {
    glm::dvec3 u = glm::normalize(p - glm::dot(p, at) * at), v = glm::normalize(q - glm::dot(q, at) * at);
    return std::acos(glm::clamp(glm::dot(u, v), -1.0, 1.0));
  };
  return angle(t.a, t.b, t.c) + angle(t.b, t.c, t.a) + angle(t.c, t.a, t.b) - M_PI;
}

bool inside(const SphTri& t, glm::dvec3 d) {
  double s = glm::sign(glm::dot(t.a, glm::cross(t.b, t.c)));
  return s * glm::dot(d, glm::cross(t.a, t.b)) >= -1e-6 && s * glm::dot(d, glm::cross(t.b, t.c)) >= -1e-6 &&
         s * glm::dot(d, glm::cross(t.c, t.a)) >= -1e-6;
}

// The four triangles between the arcs' midpoints tile the triangle exactly (great arcs).
std::vector<SphTri> split4(const SphTri& t) {
  glm::dvec3 ab = glm::normalize(t.a + t.b), bc = glm::normalize(t.b + t.c), ca = glm::normalize(t.c + t.a);
  return {{t.a, ab, ca}, {ab, t.b, bc}, {ca, bc, t.c}, {ab, bc, ca}};
}

SphTri triangle_seen_from(glm::dvec3 p, glm::dvec3 v0, glm::dvec3 v1, glm::dvec3 v2) {
  return {glm::normalize(v0 - p), glm::normalize(v1 - p), glm::normalize(v2 - p)};
}

const std::vector<SphTri> kSphericalTriangles = {
    {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}},                                                // an octant: pi / 2
    triangle_seen_from({0.1, 0.05, 0}, {-1, -1, 0.02}, {1, -1, 0.02}, {0, 1, 0.02}),  // nearly a hemisphere
    triangle_seen_from({0, 0, 0}, {-1, -0.01, 1}, {1, -0.01, 1}, {0, 0.02, 1}),       // a sliver
    triangle_seen_from({0, 0, 0}, {0, 0, 1}, {0.205, 0, 1}, {0, 0.205, 1}),           // about 0.02 sr, the least
};

TEST(Sampling, SphericalTriangleAreaAgreesWithGirard) {
  EXPECT_NEAR(f.spherical_triangle_area(vec3(1, 0, 0), vec3(0, 1, 0), vec3(0, 0, 1)), M_PI / 2.0, 1e-6);
  for (const SphTri& t : kSphericalTriangles) {
    double area = f.spherical_triangle_area(vec3(t.a), vec3(t.b), vec3(t.c));
    EXPECT_NEAR(area, girard_area(t), 1e-5 * std::max(1.0, girard_area(t)) + 1e-7);
    EXPECT_NEAR(f.spherical_triangle_area(vec3(t.c), vec3(t.b), vec3(t.a)), area, 1e-6);  // either winding
  }
}

// Arvo's samples fall inside the triangle and uniformly: each of its 16 triangles of the
// second midpoint subdivision receives its share of the area (15 degrees of freedom,
// rejected at p = 0.001, critical value 37.7). Every vertex takes its turn as the one the
// map starts from.
void expect_uniform_spherical_triangle(const SphTri& t) {
  std::vector<SphTri> bins;
  for (const SphTri& q : split4(t))
    for (const SphTri& r : split4(q)) bins.push_back(r);
  const double area = girard_area(t);
  std::vector<double> counts(bins.size(), 0.0), expected;
  for (const SphTri& r : bins) expected.push_back(girard_area(r) / area);
  const float omega = f.spherical_triangle_area(vec3(t.a), vec3(t.b), vec3(t.c));
  const int samples = 1000000;
  uint state = f.rng_init(11u, 5u, 0u);
  const double side = glm::sign(glm::dot(t.a, glm::cross(t.b, t.c)));
  for (int i = 0; i < samples; ++i) {
    glm::dvec3 d(f.sample_spherical_triangle(vec3(t.a), vec3(t.b), vec3(t.c), omega, f.rng_next2(state)));
    ASSERT_NEAR(glm::length(d), 1.0, 1e-5);
    for (auto [p, q] : {std::pair{t.a, t.b}, {t.b, t.c}, {t.c, t.a}})  // inside, up to rounding
      ASSERT_GT(side * glm::dot(d, glm::normalize(glm::cross(p, q))), -1e-5) << "area " << area;
    auto bin = std::find_if(bins.begin(), bins.end(), [&](const SphTri& r) { return inside(r, d); });
    if (bin != bins.end()) counts[static_cast<std::size_t>(bin - bins.begin())] += 1.0;
  }
  EXPECT_LT(chi_square(counts, expected, samples), 37.7) << "area " << area;
}

TEST(Sampling, SphericalTriangleIsUniformInSolidAngle) {
  for (const SphTri& t : kSphericalTriangles) {
    expect_uniform_spherical_triangle(t);
    expect_uniform_spherical_triangle({t.b, t.c, t.a});
    expect_uniform_spherical_triangle({t.c, t.a, t.b});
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
