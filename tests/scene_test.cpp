// scene.cpp: transforms (scale, then X, Y, Z rotations, then translation), quads as two
// triangles facing edge_u x edge_v, and moving objects after loading.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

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

// All three rotations at once, against rotations written out by hand: X first, then Y, then Z.
TEST(Scene, TransformOrderWithEveryAngle) {
  const auto rad = [](float deg) { return deg * static_cast<float>(M_PI) / 180.0f; };
  const auto rot_x = [](vec3 p, float a) {
    return vec3(p.x, std::cos(a) * p.y - std::sin(a) * p.z, std::sin(a) * p.y + std::cos(a) * p.z);
  };
  const auto rot_y = [](vec3 p, float a) {
    return vec3(std::cos(a) * p.x + std::sin(a) * p.z, p.y, -std::sin(a) * p.x + std::cos(a) * p.z);
  };
  const auto rot_z = [](vec3 p, float a) {
    return vec3(std::cos(a) * p.x - std::sin(a) * p.y, std::sin(a) * p.x + std::cos(a) * p.y, p.z);
  };
  Transform t;
  t.scale = vec3(2, 3, 4);
  t.rotate_deg = vec3(30, 40, 50);
  t.translate = vec3(10, 20, 30);
  const vec3 p(1, -2, 0.5f);
  const vec3 expected = rot_z(rot_y(rot_x(p * t.scale, rad(30)), rad(40)), rad(50)) + t.translate;
  expect_near(vec3(t.matrix() * vec4(p, 1)), expected);
}

// A face whose vertex normals are its face normal keeps them its face normal under a
// non-uniform scale (the inverse transpose; the matrix itself would tilt them).
TEST(Scene, FlatNormalsStayFaceNormalsUnderNonUniformScale) {
  const auto obj = std::filesystem::temp_directory_path() / "octrace-flat-normals.obj";
  std::ofstream(obj) << "v 0 0 0\nv 1 0 0\nv 0 1 1\nvn 0 -0.70710678 0.70710678\nf 1//1 2//1 3//1\n";
  Scene s = test::scene_from_json(R"({"camera": {"position": [0, 0, 5], "look_at": [0, 0, 0]},
    "materials": {"m": {}}, "objects": [{"type": "mesh", "file": ")" +
                                  obj.string() + R"(", "material": "m",
      "transform": {"scale": [1, 3, 0.5], "rotate_deg": [10, 20, 30]}}]})");
  std::filesystem::remove(obj);
  ASSERT_EQ(s.triangles().size(), 1u);
  const WorldTriangle& t = s.triangles()[0];
  ASSERT_TRUE(t.vertex_normals);
  const vec3 face = glm::normalize(glm::cross(t.p[1] - t.p[0], t.p[2] - t.p[0]));
  for (const vec3& n : t.n) expect_near(n, face, 1e-5f);
}

// A sphere moved with a non-uniform scale keeps its centre's image and takes the largest
// scale as its radius's (a sphere stays a sphere).
TEST(Scene, ScaledSphereTakesTheLargestScale) {
  Scene s = test::scene_from_json(R"({"camera": {"position": [0, 0, 5], "look_at": [0, 0, 0]},
    "materials": {"m": {}}, "objects": [{"type": "sphere", "center": [1, 0, 0], "radius": 0.5, "material": "m"}]})");
  Transform t;
  t.scale = vec3(1, -3, 2);
  t.translate = vec3(0, 1, 0);
  s.set_transform(0, t);
  ASSERT_EQ(s.spheres().size(), 1u);
  EXPECT_FLOAT_EQ(s.spheres()[0].radius, 1.5f);
  expect_near(s.spheres()[0].center, vec3(1, 1, 0));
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
