// camera.glsl and make_frame_params: rays through the image match the field of view,
// the aspect ratio and the near-clip plane.
#include <gtest/gtest.h>

#include "scene/gpu_scene.h"
#include "shaders/kernels.h"
#include "support/test_scenes.h"

namespace ot {
namespace {

glsl::SceneKernel kernel(const Scene& scene, int w, int h) {
  glsl::SceneKernel k;
  GpuScene gpu = build_gpu_scene(scene);
  k.params = make_frame_params(scene, gpu, w, h, 0, 0);
  return k;
}

Scene camera_scene(const char* camera) { return test::scene_from_json(std::string(R"({"camera": )") + camera + "}"); }

TEST(Camera, CentreLooksAtTarget) {
  Scene s = camera_scene(R"({"position": [1, 2, 3], "look_at": [4, 6, 3], "fov_y": 50})");
  auto k = kernel(s, 300, 200);
  vec3 d = k.camera_direction(vec2(150.0f, 100.0f));
  EXPECT_NEAR(d.x, 0.6f, 1e-6f);
  EXPECT_NEAR(d.y, 0.8f, 1e-6f);
  EXPECT_NEAR(d.z, 0.0f, 1e-6f);
  EXPECT_EQ(k.camera_origin(d), vec3(1, 2, 3));
}

TEST(Camera, EdgesSpanTheFieldOfView) {
  Scene s = camera_scene(R"({"position": [0, 0, 0], "look_at": [0, 0, -1], "fov_y": 60})");
  auto k = kernel(s, 400, 200);
  vec3 top = k.camera_direction(vec2(200.0f, 0.0f)), bottom = k.camera_direction(vec2(200.0f, 200.0f));
  EXPECT_NEAR(glm::degrees(std::acos(glm::dot(top, bottom))), 60.0f, 1e-3f);
  EXPECT_GT(top.y, 0.0f);  // image y grows downwards
  vec3 left = k.camera_direction(vec2(0.0f, 100.0f)), right = k.camera_direction(vec2(400.0f, 100.0f));
  float half_h = std::tan(glm::radians(30.0f)), half_w = 2.0f * half_h;  // aspect 2:1
  EXPECT_NEAR(right.x / -right.z, half_w, 1e-5f);
  EXPECT_NEAR(left.x / -left.z, -half_w, 1e-5f);
  // With up = +y and looking along -z, image right is +x.
  EXPECT_GT(right.x, 0.0f);
}

TEST(Camera, RaysStartOnTheNearClipPlane) {
  Scene s = camera_scene(R"({"position": [0, 0, 0], "look_at": [0, 0, 10], "fov_y": 90, "near_clip": 2.5})");
  auto k = kernel(s, 64, 64);
  for (vec2 p : {vec2(0.0f), vec2(32.0f), vec2(64.0f, 0.0f), vec2(10.0f, 50.0f)}) {
    vec3 d = k.camera_direction(p);
    vec3 o = k.camera_origin(d);
    EXPECT_NEAR(o.z, 2.5f, 1e-5f);  // on the plane, not on a sphere
    EXPECT_NEAR(glm::length(glm::cross(o, d)), 0.0f, 1e-5f);
  }
}

}  // namespace
}  // namespace ot
