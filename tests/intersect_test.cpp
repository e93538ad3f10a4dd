// intersect.glsl: Moeller-Trumbore and the robust sphere test, through the C++ mirror.
#include <gtest/gtest.h>

#include <random>

#include "shaders/kernels.h"

namespace ot::glsl {
namespace {

struct Fixture {
  std::vector<Triangle> tris;
  std::vector<Sphere> spheres;
  SceneKernel k;
  void bind() {
    k.triangles = tris;
    k.spheres = spheres;
    k.params.num_triangles = static_cast<uint>(tris.size());
    k.params.num_spheres = static_cast<uint>(spheres.size());
  }
};

Triangle tri(vec3 a, vec3 b, vec3 c) { return {a, 0u, b - a, 0u, c - a, 0u}; }

TEST(Intersect, TriangleHitAndBarycentrics) {
  Fixture fx;
  fx.tris = {tri({0, 0, 0}, {1, 0, 0}, {0, 1, 0})};
  fx.bind();
  vec2 uv(0.0f);
  float t = fx.k.intersect_triangle(0, vec3(0.25f, 0.5f, 2.0f), vec3(0, 0, -1), 0.0f, OT_INF, uv);
  EXPECT_FLOAT_EQ(t, 2.0f);
  EXPECT_FLOAT_EQ(uv.x, 0.25f);
  EXPECT_FLOAT_EQ(uv.y, 0.5f);
  // Both sides are hit.
  EXPECT_FLOAT_EQ(fx.k.intersect_triangle(0, vec3(0.25f, 0.25f, -3.0f), vec3(0, 0, 1), 0.0f, OT_INF, uv), 3.0f);
}

TEST(Intersect, TriangleMisses) {
  Fixture fx;
  fx.tris = {tri({0, 0, 0}, {1, 0, 0}, {0, 1, 0})};
  fx.bind();
  vec2 uv(0.0f);
  EXPECT_EQ(fx.k.intersect_triangle(0, vec3(0.6f, 0.6f, 1.0f), vec3(0, 0, -1), 0.0f, OT_INF, uv), OT_INF);  // outside
  EXPECT_EQ(fx.k.intersect_triangle(0, vec3(0.2f, 0.2f, 1.0f), vec3(1, 0, 0), 0.0f, OT_INF, uv), OT_INF);   // parallel
  EXPECT_EQ(fx.k.intersect_triangle(0, vec3(0.2f, 0.2f, 1.0f), vec3(0, 0, 1), 0.0f, OT_INF, uv), OT_INF);   // behind
  EXPECT_EQ(fx.k.intersect_triangle(0, vec3(0.2f, 0.2f, 1.0f), vec3(0, 0, -1), 0.0f, 0.5f, uv), OT_INF);  // beyond tmax
  EXPECT_EQ(fx.k.intersect_triangle(0, vec3(0.2f, 0.2f, 1.0f), vec3(0, 0, -1), 1.5f, OT_INF, uv),
            OT_INF);  // before tmin
  EXPECT_FLOAT_EQ(fx.k.intersect_triangle(0, vec3(0.2f, 0.2f, 1.0f), vec3(0, 0, -1), 0.0f, 1.0f, uv),
                  1.0f);  // tmax inclusive
}

TEST(Intersect, DegenerateTriangleIsNeverHit) {
  Fixture fx;
  fx.tris = {Triangle{vec3(0.0f), 0u, vec3(0.0f), 0u, vec3(0.0f), 0u}};
  fx.bind();
  vec2 uv(0.0f);
  for (vec3 d : {vec3(0, 0, -1), vec3(1, 0, 0), glm::normalize(vec3(1, 1, 1))}) {
    EXPECT_EQ(fx.k.intersect_triangle(0, -d, d, 0.0f, OT_INF, uv), OT_INF);
  }
}

TEST(Intersect, SphereFromOutsideAndInside) {
  Fixture fx;
  fx.spheres = {{vec3(0, 0, -5), 1.0f, 0u, 0u, 0u, 0u}};
  fx.bind();
  EXPECT_FLOAT_EQ(fx.k.intersect_sphere(0, vec3(0.0f), vec3(0, 0, -1), 0.0f, OT_INF), 4.0f);
  EXPECT_FLOAT_EQ(fx.k.intersect_sphere(0, vec3(0, 0, -5), vec3(0, 0, -1), 0.0f, OT_INF), 1.0f);  // inside
  EXPECT_EQ(fx.k.intersect_sphere(0, vec3(0.0f), vec3(0, 1, 0), 0.0f, OT_INF), OT_INF);
  EXPECT_FLOAT_EQ(fx.k.intersect_sphere(0, vec3(0.0f), vec3(0, 0, -1), 4.5f, OT_INF), 6.0f);  // far side
  EXPECT_FLOAT_EQ(fx.k.intersect_sphere(0, vec3(0.0f), vec3(0, 0, -2), 0.0f, OT_INF), 2.0f);  // unnormalised direction
}

// Large radii and far hits. The reference is exact (double) for the float inputs the
// kernel gets; what remains is forming o - c in float, worth an ulp of the centre's
// coordinates. The textbook b^2 - c loses every digit here (radius 1 at 1e6: b^2 ~ 1e12).
TEST(Intersect, SphereIsAccurateForLargeRadiiAndFarHits) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (double radius : {1.0, 1e3, 1e4, 1e5}) {
    for (double distance : {10.0, 1e4, 1e6}) {
      double worst = 0.0;
      for (int i = 0; i < 200; ++i) {
        vec3 c = vec3(glm::normalize(glm::dvec3(u(rng), u(rng), u(rng))) * (distance + radius));
        vec3 o = vec3(glm::dvec3(u(rng), u(rng), u(rng)));
        glm::dvec3 target = glm::dvec3(c) + glm::normalize(glm::dvec3(u(rng), u(rng), u(rng))) * radius * 0.7;
        vec3 d = vec3(glm::normalize(target - glm::dvec3(o)));
        // Reference in double on exactly these float inputs: the near root of |o + t d - c| = r.
        glm::dvec3 f = glm::dvec3(o) - glm::dvec3(c), dd = glm::dvec3(d);
        double a = glm::dot(dd, dd), b = glm::dot(f, dd), disc = b * b - a * (glm::dot(f, f) - radius * radius);
        ASSERT_GT(disc, 0.0);
        double ref = (-b - std::sqrt(disc)) / a;
        Fixture fx;
        fx.spheres = {{c, static_cast<float>(radius), 0u, 0u, 0u, 0u}};
        fx.bind();
        float t = fx.k.intersect_sphere(0, o, d, 0.0f, OT_INF);
        ASSERT_NE(t, OT_INF) << "radius " << radius << " distance " << distance;
        double ulp_c = std::ldexp(1.0, std::ilogb(distance + radius) - 23);
        worst = std::max(worst, std::abs(double(t) - ref) / (4.0 * ulp_c + 1e-6 * ref));
      }
      EXPECT_LT(worst, 1.0) << "radius " << radius << " distance " << distance;
    }
  }
}

TEST(Intersect, ClosestHitPrefersLowerIdOnTies) {
  Fixture fx;
  fx.tris = {tri({0, 0, 0}, {1, 0, 0}, {0, 1, 0}), tri({0, 0, 0}, {1, 0, 0}, {0, 1, 0})};
  fx.bind();
  SceneKernel::Hit best{OT_INF, OT_NO_PRIM, vec2(0.0f)};
  fx.k.consider_triangle(1, vec3(0.1f, 0.1f, 1.0f), vec3(0, 0, -1), 0.0f, best);
  fx.k.consider_triangle(0, vec3(0.1f, 0.1f, 1.0f), vec3(0, 0, -1), 0.0f, best);
  EXPECT_EQ(best.prim, 0u);
}

TEST(Intersect, OffsetOriginLeavesTheSurface) {
  Fixture fx;
  std::mt19937 rng(9);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (float scale : {1e-3f, 1.0f, 1e3f, 1e5f}) {
    for (int i = 0; i < 1000; ++i) {
      vec3 a = scale * vec3(u(rng), u(rng), u(rng)), b = a + scale * vec3(u(rng), u(rng), 0.0f) * 0.1f,
           c = a + scale * vec3(0.0f, u(rng), u(rng)) * 0.1f;
      fx.tris = {tri(a, b, c)};
      fx.bind();
      vec3 n = glm::normalize(glm::cross(b - a, c - a));
      vec3 p = a + 0.3f * (b - a) + 0.3f * (c - a);
      vec3 o = fx.k.offset_ray_origin(p, n);
      vec2 uv(0.0f);
      // A ray leaving to the side of n must not hit its own triangle again.
      vec3 d = glm::normalize(n + 0.9f * glm::normalize(b - a));
      EXPECT_EQ(fx.k.intersect_triangle(0, o, d, 0.0f, OT_INF, uv), OT_INF) << scale;
    }
  }
}

}  // namespace
}  // namespace ot::glsl
