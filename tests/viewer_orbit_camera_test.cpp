// The viewer's camera controls (viewer/orbit_camera.h): what each motion keeps fixed, which
// way it turns, and that no motion can make the camera basis degenerate.
#include <gtest/gtest.h>

#include "viewer/orbit_camera.h"
#include "viewer_test_util.h"

namespace ot::viewer {
namespace {

Camera start_camera() {
  Camera c;
  c.position = vec3(1.0f, 2.0f, 6.0f);
  c.look_at = vec3(0.5f, 1.0f, -1.0f);
  c.up = vec3(0.0f, 1.0f, 0.0f);
  c.fov_y = 45.0f;
  return c;
}

void expect_near(vec3 a, vec3 b, float tol) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

float polar(const OrbitCamera& c) { return std::acos(glm::dot(glm::normalize(c.position - c.target), c.up)); }

TEST(ViewerCamera, RoundTripIsExact) {
  const Camera c = start_camera();
  const Camera back = OrbitCamera::from(c).camera();
  EXPECT_EQ(back.position, c.position);
  EXPECT_EQ(back.look_at, c.look_at);
  EXPECT_EQ(back.up, c.up);
  EXPECT_EQ(back.fov_y, c.fov_y);
}

TEST(ViewerCamera, UpIsNormalised) {
  Camera c = start_camera();
  c.up = vec3(0.0f, 0.0f, 3.0f);
  EXPECT_EQ(OrbitCamera::from(c).up, vec3(0.0f, 0.0f, 1.0f));
}

TEST(ViewerCamera, OrbitKeepsTargetAndDistance) {
  OrbitCamera c = OrbitCamera::from(start_camera());
  const vec3 target = c.target;
  const float d = c.distance();
  c.orbit(vec2(37.0f, -12.0f));
  EXPECT_EQ(c.target, target);
  EXPECT_NEAR(c.distance(), d, 1e-4f * d);
}

TEST(ViewerCamera, OrbitDirections) {
  const OrbitCamera before = OrbitCamera::from(start_camera());
  OrbitCamera right = before;
  right.orbit(vec2(20.0f, 0.0f));
  // Dragging right turns the scene right: the eye goes to its left.
  EXPECT_LT(glm::dot(right.position - before.position, before.right()), 0.0f);
  EXPECT_NEAR(polar(right), polar(before), 1e-5f);  // a horizontal drag keeps the height angle
  OrbitCamera down = before;
  down.orbit(vec2(0.0f, 20.0f));
  EXPECT_GT(glm::dot(down.position - before.position, before.up), 0.0f);  // dragging down lifts the eye
  EXPECT_NEAR(polar(before) - polar(down), 20.0f * kOrbitRadiansPerPixel, 1e-4f);
}

TEST(ViewerCamera, OrbitNeverReachesThePole) {
  for (float dy : {-1e5f, 1e5f}) {
    OrbitCamera c = OrbitCamera::from(start_camera());
    c.orbit(vec2(3.0f, dy));
    const float p = polar(c);
    EXPECT_GE(p, kMinPolarRadians - 1e-4f);
    EXPECT_LE(p, kPi - kMinPolarRadians + 1e-4f);
    // The renderer's camera basis stays finite.
    Scene s = test::spheres_scene();
    s.camera = c.camera();
    const gpu::FrameParams f = make_frame_params(s, build_gpu_scene(s), 64, 64, 0, 0);
    EXPECT_TRUE(finite(f.cam_right) && finite(f.cam_up) && finite(f.cam_forward));
    EXPECT_GT(glm::length(f.cam_right), 0.1f);
  }
}

TEST(ViewerCamera, LookKeepsTheEye) {
  const OrbitCamera before = OrbitCamera::from(start_camera());
  OrbitCamera c = before;
  c.look(vec2(25.0f, 0.0f));
  EXPECT_EQ(c.position, before.position);
  EXPECT_NEAR(c.distance(), before.distance(), 1e-4f);
  EXPECT_GT(glm::dot(c.forward(), before.right()), 0.0f);  // dragging right looks right
  OrbitCamera d = before;
  d.look(vec2(0.0f, 25.0f));
  EXPECT_LT(glm::dot(d.forward(), before.up), glm::dot(before.forward(), before.up));  // down looks down
}

TEST(ViewerCamera, PanMovesTheTargetPlaneWithTheCursor) {
  Scene s = test::spheres_scene();
  s.camera = start_camera();
  const int w = 320, h = 200;
  const vec3 target = s.camera.look_at;
  const vec2 before = test::project(s, w, h, target);
  OrbitCamera c = OrbitCamera::from(s.camera);
  const vec2 drag(30.0f, -14.0f);
  c.pan(drag, static_cast<float>(h));
  EXPECT_NEAR(c.distance(), glm::length(target - s.camera.position), 1e-4f);
  s.camera = c.camera();
  const vec2 after = test::project(s, w, h, target);  // the old target, seen by the new camera
  EXPECT_NEAR(after.x - before.x, drag.x, 1e-2f);
  EXPECT_NEAR(after.y - before.y, drag.y, 1e-2f);
}

TEST(ViewerCamera, DollyApproachesButNeverPasses) {
  OrbitCamera c = OrbitCamera::from(start_camera());
  const float d = c.distance();
  const vec3 dir = c.forward();
  c.dolly(2.0f, 0.01f);
  EXPECT_NEAR(c.distance(), d * kDollyPerStep * kDollyPerStep, 1e-4f);
  expect_near(c.forward(), dir, 1e-5f);
  c.dolly(-2.0f, 0.01f);
  EXPECT_NEAR(c.distance(), d, 1e-4f);
  c.dolly(1000.0f, 0.01f);
  EXPECT_NEAR(c.distance(), 0.01f, 1e-5f);
  expect_near(c.forward(), dir, 1e-3f);
  EXPECT_EQ(c.target, start_camera().look_at);
}

TEST(ViewerCamera, FlyMovesEyeAndTargetTogether) {
  const OrbitCamera before = OrbitCamera::from(start_camera());
  OrbitCamera c = before;
  c.fly(vec3(0.0f, 0.0f, 1.0f), 2.0f);
  expect_near(c.position, before.position + 2.0f * before.forward(), 1e-5f);
  expect_near(c.target - c.position, before.target - before.position, 1e-5f);
  c = before;
  c.fly(vec3(1.0f, 1.0f, 0.0f), 1.0f);
  expect_near(c.position, before.position + before.right() + before.up, 1e-5f);
}

}  // namespace
}  // namespace ot::viewer
