// scene.cpp: transforms (scale, then X, Y, Z rotations, then translation), quads as two
// triangles facing edge_u x edge_v, and moving objects after loading.
#include <gtest/gtest.h>

#include "support/test_scenes.h"

namespace ot {
namespace {

void expect_near(vec3 a, vec3 b, float eps = 1e-4f) {
  EXPECT_NEAR(a.x, b.x, eps);
  EXPECT_NEAR(a.y, b.y, eps);
  EXPECT_NEAR(a.z, b.z, eps);
}

TEST(Scene, TransformOrder) {
  Transform t;
  t.scale = vec3(2, 3, 4);
  t.rotate_deg = vec3(90, 90, 0);
  t.translate = vec3(10, 20, 30);
  // (1, 1, 1) -> scale (2, 3, 4) -> rotate X 90: (2, -4, 3) -> rotate Y 90: (3, -4, -2) -> translate.
  vec3 p = vec3(t.matrix() * vec4(1, 1, 1, 1));
  expect_near(p, vec3(13, 16, 28));
  Transform z;
  z.rotate_deg = vec3(0, 0, 90);
  expect_near(vec3(z.matrix() * vec4(1, 0, 0, 1)), vec3(0, 1, 0));
}

TEST(Scene, QuadIsTwoTrianglesFacingUCrossV) {
  Scene s = test::scene_from_json(R"({"camera": {"position": [0, 0, 5], "look_at": [0, 0, 0]},
    "materials": {"m": {}}, "objects": [{"type": "quad", "origin": [0, 0, 0], "edge_u": [2, 0, 0], "edge_v": [0, 3, 0], "material": "m"}]})");
  ASSERT_EQ(s.triangles().size(), 2u);
  float area = 0.0f;
  for (const WorldTriangle& t : s.triangles()) {
    vec3 n = glm::cross(t.p[1] - t.p[0], t.p[2] - t.p[0]);
    EXPECT_GT(n.z, 0.0f);
    area += 0.5f * glm::length(n);
  }
  EXPECT_FLOAT_EQ(area, 6.0f);
}

TEST(Scene, MovingAnObjectChangesOnlyItsGeometry) {
  Scene s = test::scene_from_json(R"({"camera": {"position": [0, 0, 5], "look_at": [0, 0, 0]},
    "materials": {"m": {}}, "objects": [
      {"type": "quad", "origin": [0, 0, 0], "edge_u": [1, 0, 0], "edge_v": [0, 1, 0], "material": "m"},
      {"type": "sphere", "center": [1, 2, 3], "radius": 0.5, "material": "m"},
      {"type": "quad", "origin": [5, 0, 0], "edge_u": [1, 0, 0], "edge_v": [0, 1, 0], "material": "m"}]})");
  auto before = s.triangles();
  Transform t;
  t.translate = vec3(0, 0, 7);
  t.scale = vec3(2.0f);
  s.set_transform(1, t);
  EXPECT_EQ(s.spheres()[0].center, vec3(2, 4, 13));
  EXPECT_FLOAT_EQ(s.spheres()[0].radius, 1.0f);
  s.set_transform(2, t);
  expect_near(s.triangles()[2].p[0], vec3(10, 0, 7));
  expect_near(s.triangles()[0].p[1], before[0].p[1]);
  EXPECT_EQ(s.first_triangle(2), 2u);
  EXPECT_EQ(s.triangle_count(2), 2u);
}

TEST(Scene, MeshNormalsFollowTheTransform) {
  test::asset("deer/deer_1508.obj");
  // Also mirrored (one negative scale): the faces are wound the other way, so that their
  // front (v1 - v0) x (v2 - v0), the side that emits, stays on the vertex normals' side.
  for (const char* scale : {"[1, 3, 1]", "[-1, 3, 1]", "[-1, -3, -1]"}) {
    Scene s = test::scene_from_json(R"({"camera": {"position": [0, 0, 5], "look_at": [0, 0, 0]},
    "materials": {"m": {}}, "objects": [{"type": "mesh", "file": "../assets/models/deer/deer_1508.obj", "material": "m",
      "transform": {"scale": )" + std::string(scale) +
                                    R"(, "rotate_deg": [0, 0, 30]}}]})");
    ASSERT_FALSE(s.triangles().empty());
    int agreeing = 0;
    for (const WorldTriangle& t : s.triangles()) {
      ASSERT_TRUE(t.vertex_normals);
      vec3 ng = glm::cross(t.p[1] - t.p[0], t.p[2] - t.p[0]);
      if (glm::length(ng) == 0.0f) continue;
      vec3 ns = glm::normalize(t.n[0] + t.n[1] + t.n[2]);
      agreeing += glm::dot(ns, glm::normalize(ng)) > 0.0f;
      for (const vec3& n : t.n) {
        float len = glm::length(n);
        EXPECT_TRUE(len == 0.0f || std::abs(len - 1.0f) < 1e-4f) << len;  // unit, or zero where the file's was unusable
      }
    }
    // Transformed with the inverse transpose, vertex normals stay on the faces' side.
    EXPECT_GT(agreeing, static_cast<int>(s.triangles().size() * 9 / 10)) << "scale " << scale;
  }
}

TEST(Scene, MirroredQuadKeepsItsFront) {
  // (Quads take transforms in the viewer, where they can be scaled and moved.)
  Scene s = test::scene_from_json(
      R"({"camera": {"position": [0, 0, 5], "look_at": [0, 0, 0]}, "materials": {"m": {}}, "objects": [
        {"type": "quad", "origin": [0, 0, 0], "edge_u": [1, 0, 0], "edge_v": [0, 1, 0], "material": "m"}]})");
  // edge_u x edge_v is +z; mirrored in z as well, the front follows the mirror to -z.
  for (vec3 scale : {vec3(-1, 1, 1), vec3(1, -1, 1), vec3(-1, -1, -1)}) {
    Transform t;
    t.scale = scale;
    s.set_transform(0, t);
    for (const WorldTriangle& tri : s.triangles()) {
      vec3 ng = glm::normalize(glm::cross(tri.p[1] - tri.p[0], tri.p[2] - tri.p[0]));
      EXPECT_NEAR(ng.z, scale.z, 1e-6f) << scale.x << " " << scale.y << " " << scale.z;
    }
  }
}

}  // namespace
}  // namespace ot
