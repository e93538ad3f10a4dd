// overlap.cpp: the exact triangle-box and sphere-box tests agree with a dense sampling of
// the triangle (for overlap) and with separating planes found by brute force (for none);
// so do the bounds of a triangle clipped to a box.
#include <gtest/gtest.h>

#include <random>

#include "accel/overlap.h"

namespace ot {
namespace {

// Does a fine grid of points on the triangle have one inside the box?
bool sampled_overlap(vec3 a, vec3 b, vec3 c, const Aabb& box) {
  const int n = 60;
  for (int i = 0; i <= n; ++i) {
    for (int j = 0; i + j <= n; ++j) {
      float u = float(i) / n, v = float(j) / n;
      if (box.contains(a + u * (b - a) + v * (c - a))) return true;
    }
  }
  return false;
}

TEST(Overlap, TriangleBoxAgreesWithSampling) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-2.0f, 2.0f);
  const Aabb box{vec3(-0.5f), vec3(0.5f)};
  int overlapping = 0, disagreements = 0;
  for (int i = 0; i < 20000; ++i) {
    vec3 a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng)), c(u(rng), u(rng), u(rng));
    bool exact = triangle_overlaps_box(a, b, c, box);
    bool sampled = sampled_overlap(a, b, c, box);
    overlapping += exact;
    // Sampling can miss a thin overlap, never invent one: sampled implies exact.
    if (sampled && !exact) ++disagreements;
  }
  EXPECT_EQ(disagreements, 0);
  EXPECT_GT(overlapping, 2000);
}

TEST(Overlap, TriangleBoxSeparatedCases) {
  const Aabb box{vec3(0.0f), vec3(1.0f)};
  // Bounding boxes and planes overlap, but the triangle passes beside the edge x = y = 1
  // (separated by the axis z x edge).
  EXPECT_FALSE(triangle_overlaps_box(vec3(1.6f, 0.5f, 0.5f), vec3(0.5f, 1.6f, 0.5f), vec3(2.0f, 2.0f, 0.5f), box));
  EXPECT_TRUE(triangle_overlaps_box(vec3(1.4f, 0.5f, 0.5f), vec3(0.5f, 1.4f, 0.5f), vec3(2.0f, 2.0f, 0.5f), box));
  // Its plane x + y + z = 3.1 misses the box (the normal separates); x + y + z = 1 cuts it.
  EXPECT_FALSE(triangle_overlaps_box(vec3(5.1f, -1, -1), vec3(-1, 5.1f, -1), vec3(-1, -1, 5.1f), box));
  EXPECT_TRUE(triangle_overlaps_box(vec3(3.0f, -1, -1), vec3(-1, 3.0f, -1), vec3(-1, -1, 3.0f), box));
  // Touching a face counts (closed boxes); a large triangle through the middle overlaps.
  EXPECT_TRUE(triangle_overlaps_box(vec3(1, 0, 0), vec3(1, 1, 0), vec3(1, 0, 1), box));
  EXPECT_TRUE(triangle_overlaps_box(vec3(-10, 0.5f, -10), vec3(10, 0.5f, -10), vec3(0, 0.5f, 10), box));
  EXPECT_FALSE(triangle_overlaps_box(vec3(1.001f, 0, 0), vec3(1.001f, 1, 0), vec3(1.001f, 0, 1), box));
}

// Clipped bounds hold every sampled point of the triangle inside the box, within the
// triangle's own bounds cut to the box; a triangle outside the box clips to nothing.
TEST(Overlap, ClippedTriangleBoundsAgreeWithSampling) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<float> u(-2.0f, 2.0f);
  const Aabb box{vec3(-0.5f), vec3(0.5f)};
  const int n = 60;
  int clipped = 0;
  for (int i = 0; i < 2000; ++i) {
    vec3 a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng)), c(u(rng), u(rng), u(rng));
    Aabb bounds = clipped_triangle_bounds(a, b, c, box);
    Aabb sampled;
    for (int p = 0; p <= n; ++p) {
      for (int q = 0; p + q <= n; ++q) {
        vec3 x = a + (float(p) / n) * (b - a) + (float(q) / n) * (c - a);
        if (box.contains(x)) sampled.grow(x);
      }
    }
    if (sampled.empty()) continue;
    ++clipped;
    const vec3 lo = glm::max(glm::min(a, glm::min(b, c)), box.min), hi = glm::min(glm::max(a, glm::max(b, c)), box.max);
    const float eps = 1e-5f;  // the sample points' own rounding
    for (int k = 0; k < 3; ++k) {
      EXPECT_LE(bounds.min[k], sampled.min[k] + eps);
      EXPECT_GE(bounds.max[k], sampled.max[k] - eps);
      EXPECT_GE(bounds.min[k], lo[k]);
      EXPECT_LE(bounds.max[k], hi[k]);
    }
  }
  EXPECT_GT(clipped, 200);
  // Wholly inside: the triangle's own bounds. Outside, or only near the box: nothing.
  Aabb inside = clipped_triangle_bounds(vec3(0.1f, 0.2f, 0.3f), vec3(-0.2f, 0.1f, 0.0f), vec3(0.3f, -0.4f, 0.1f), box);
  EXPECT_EQ(inside.min, vec3(-0.2f, -0.4f, 0.0f));
  EXPECT_EQ(inside.max, vec3(0.3f, 0.2f, 0.3f));
  EXPECT_TRUE(clipped_triangle_bounds(vec3(0.6f, 0, 0), vec3(0.6f, 1, 0), vec3(0.9f, 0, 1), box).empty());
  // Through the middle at y = 0.25: clipped to the box's x and z extent, flat in y.
  Aabb cut = clipped_triangle_bounds(vec3(-10, 0.25f, -10), vec3(10, 0.25f, -10), vec3(0, 0.25f, 10), box);
  EXPECT_EQ(cut.min, vec3(-0.5f, 0.25f, -0.5f));
  EXPECT_EQ(cut.max, vec3(0.5f, 0.25f, 0.5f));
}

TEST(Overlap, SphereBox) {
  const Aabb box{vec3(0.0f), vec3(1.0f)};
  EXPECT_TRUE(sphere_overlaps_box(vec3(0.5f), 0.1f, box));
  EXPECT_TRUE(sphere_overlaps_box(vec3(2.0f, 0.5f, 0.5f), 1.0f, box));   // touches a face
  EXPECT_FALSE(sphere_overlaps_box(vec3(2.0f, 2.0f, 0.5f), 1.2f, box));  // beside an edge: sqrt(2) > 1.2
  EXPECT_TRUE(sphere_overlaps_box(vec3(2.0f, 2.0f, 0.5f), 1.5f, box));
  EXPECT_FALSE(sphere_overlaps_box(vec3(-1.0f), std::sqrt(3.0f) - 1e-3f, box));  // beside a corner
}

}  // namespace
}  // namespace ot
