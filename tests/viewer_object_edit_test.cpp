// Editing objects in the viewer: the transform maths (viewer/object_edit.h), the mouse
// gestures that drive it (viewer/gestures.h) and the screenshot names (viewer/screenshot.h).
#include <gtest/gtest.h>

#include <set>

#include "viewer/gestures.h"
#include "viewer/object_edit.h"
#include "viewer/picking.h"
#include "viewer/screenshot.h"
#include "viewer_test_util.h"

namespace ot::viewer {
namespace {

void expect_near(vec3 a, vec3 b, float tol) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

Scene bunny_scene() {
  return test::scene_from_json(R"({"camera": {"position": [0, 0, 5], "look_at": [0, 0, 0]},
    "materials": {"m": {}, "lamp": {"emission": [1, 2, 3]}},
    "objects": [{"type": "mesh", "file": "../assets/models/bunny/bunny_336.obj",
                 "transform": {"scale": 2, "rotate_deg": [0, 30, 0], "translate": [1, 0, 0]}},
                {"type": "quad", "origin": [2, 3, 4], "edge_u": [2, 0, 0], "edge_v": [0, 0, 4], "material": "lamp"},
                {"type": "sphere", "center": [0, 1, 0], "radius": 1, "material": "m"}]})");
}

TEST(ViewerEdit, Centres) {
  const Scene s = bunny_scene();
  EXPECT_EQ(local_center(s.objects[1]), vec3(3.0f, 3.0f, 6.0f));
  EXPECT_EQ(local_center(s.objects[2]), vec3(0.0f, 1.0f, 0.0f));
  Aabb b;
  for (const vec3& p : s.objects[0].mesh->positions) b.grow(p);
  EXPECT_EQ(local_center(s.objects[0]), b.center());
  Transform t;
  t.translate = vec3(1.0f, 2.0f, 3.0f);
  EXPECT_EQ(world_center(s.objects[2], t), vec3(1.0f, 3.0f, 3.0f));
}

TEST(ViewerEdit, RotationAndScaleTurnAboutTheCentre) {
  const Scene s = bunny_scene();
  for (std::size_t i = 0; i < s.objects.size(); ++i) {
    const Object& o = s.objects[i];
    const Transform current = o.transform;
    Transform wanted = current;
    wanted.rotate_deg += vec3(10.0f, -45.0f, 20.0f);
    wanted.scale *= 1.7f;
    const Transform t = keep_point(current, wanted, local_center(o));
    expect_near(world_center(o, t), world_center(o, current), 1e-4f);
    EXPECT_EQ(t.rotate_deg, wanted.rotate_deg);
    EXPECT_EQ(t.scale, wanted.scale);
  }
}

TEST(ViewerEdit, ScaleKeepsItsSignAndIsHeldOnlyTowardItsBounds) {
  // A mirrored axis stays mirrored as it shrinks, down to kMinScale.
  EXPECT_EQ(clamp_scale(vec3(-1e-5f, 1.05f, 2.0f), vec3(-1.0f, 1.0f, 1.0f)), vec3(-kMinScale, 1.05f, 2.0f));
  // Smaller than kMinScale to begin with: a drag that shrinks it stops where it was, one
  // that grows it follows.
  EXPECT_EQ(clamp_scale(vec3(5e-5f), vec3(1e-4f)), vec3(1e-4f));
  EXPECT_EQ(clamp_scale(vec3(2e-4f), vec3(1e-4f)), vec3(2e-4f));
  EXPECT_EQ(clamp_scale(vec3(1e7f, -1e7f, 3.0f), vec3(1.0f)), vec3(kMaxScale, -kMaxScale, 3.0f));
}

TEST(ViewerEdit, PlaceCentre) {
  const Scene s = bunny_scene();
  const Transform t = place_center(s.objects[0], s.objects[0].transform, vec3(-2.0f, 0.5f, 1.0f));
  expect_near(world_center(s.objects[0], t), vec3(-2.0f, 0.5f, 1.0f), 1e-5f);
  EXPECT_EQ(t.rotate_deg, s.objects[0].transform.rotate_deg);
}

TEST(ViewerEdit, RayMeetsPlane) {
  const gpu::RayQuery r{vec3(0.0f, 0.0f, 5.0f), 0.0f, vec3(0.0f, 0.0f, -1.0f), kInf};
  const auto hit = hit_plane(r, vec3(3.0f, 4.0f, 1.0f), vec3(0.0f, 0.0f, 1.0f));
  ASSERT_TRUE(hit.has_value());
  EXPECT_EQ(*hit, vec3(0.0f, 0.0f, 1.0f));
  EXPECT_FALSE(hit_plane(r, vec3(0.0f), vec3(1.0f, 0.0f, 0.0f)).has_value());              // parallel
  EXPECT_FALSE(hit_plane(r, vec3(0.0f, 0.0f, 9.0f), vec3(0.0f, 0.0f, 1.0f)).has_value());  // behind
}

// What a drag does (app_input.cpp): the point grabbed on the object stays under the cursor.
TEST(ViewerEdit, DraggedPointFollowsTheCursor) {
  Scene s = test::spheres_scene();
  const int w = 320, h = 240;
  GpuScene gpu = build_gpu_scene(s);
  const Accel accel = build_accel(AccelKind::Bvh, gpu);
  const vec2 press = test::project(s, w, h, vec3(-1.0f, 0.1f, 0.45f));
  const Pick grab = pick(CpuTracer(gpu, accel), gpu, pixel_ray(s, gpu, w, h, press));
  ASSERT_EQ(grab.object, 1u);
  const vec3 normal = glm::normalize(s.camera.look_at - s.camera.position);
  const vec2 cursor = press + vec2(57.0f, -23.0f);
  const auto hit = hit_plane(pixel_ray(s, gpu, w, h, cursor), grab.point, normal);
  ASSERT_TRUE(hit.has_value());
  Transform t = s.objects[1].transform;
  t.translate += *hit - grab.point;
  s.set_transform(1, t);
  const vec3 moved = vec3(t.matrix() * vec4(grab.point, 1.0f));
  const vec2 seen = test::project(s, w, h, moved);
  EXPECT_NEAR(seen.x, cursor.x, 1e-2f);
  EXPECT_NEAR(seen.y, cursor.y, 1e-2f);
  // And a pick there finds the sphere again.
  gpu = build_gpu_scene(s);
  const Accel moved_accel = build_accel(AccelKind::Bvh, gpu);
  EXPECT_EQ(pick(CpuTracer(gpu, moved_accel), gpu, pixel_ray(s, gpu, w, h, cursor)).object, 1u);
}

TEST(ViewerEdit, LightsAreObjectsWithEmissiveMaterials) {
  const Scene s = bunny_scene();
  EXPECT_FALSE(is_light(s, s.materials, 0));
  EXPECT_TRUE(is_light(s, s.materials, 1));
  EXPECT_FALSE(is_light(s, s.materials, 2));
  std::vector<Material> edited = s.materials;
  edited[s.objects[1].material].emission = vec3(0.0f);
  edited[s.objects[2].material].emission = vec3(0.5f);
  EXPECT_FALSE(is_light(s, edited, 1));
  EXPECT_TRUE(is_light(s, edited, 2));
  // A mesh without a material override uses its file's materials.
  const std::vector<std::uint32_t> used = object_materials(s, 0);
  ASSERT_FALSE(used.empty());
  for (std::uint32_t m : used) EXPECT_GE(m, s.objects[0].mesh_material_base);
  EXPECT_EQ(object_materials(s, 1), std::vector<std::uint32_t>{s.objects[1].material});
  EXPECT_EQ(object_label(s, 0), "0: mesh bunny_336.obj");
  EXPECT_EQ(object_label(s, 2), "2: sphere");
}

TEST(ViewerGestures, ClickIsAPressThatNeverDragged) {
  Gestures g;
  g.press(kButtonLeft, 0, vec2(100.0f), false);
  EXPECT_EQ(g.move(vec2(102.0f, 101.0f)).mode, Drag::None);  // within the threshold
  EXPECT_FALSE(g.dragging());
  EXPECT_TRUE(g.release(kButtonLeft));
  EXPECT_FALSE(g.active());
}

TEST(ViewerGestures, DragAppliesTheWholeMotion) {
  Gestures g;
  g.press(kButtonLeft, 0, vec2(100.0f), false);
  DragStep s = g.move(vec2(110.0f, 95.0f));
  EXPECT_EQ(s.mode, Drag::Orbit);
  EXPECT_EQ(s.delta, vec2(10.0f, -5.0f));  // nothing lost to the threshold
  s = g.move(vec2(112.0f, 99.0f));
  EXPECT_EQ(s.delta, vec2(2.0f, 4.0f));
  EXPECT_EQ(s.total, vec2(12.0f, -1.0f));
  EXPECT_EQ(s.position, vec2(112.0f, 99.0f));
  EXPECT_FALSE(g.release(kButtonLeft));  // a drag is no click
}

TEST(ViewerGestures, ModesByButtonModifierAndTarget) {
  struct Case {
    int button, mods;
    bool on_selected;
    Drag mode;
  };
  for (const Case& c : {Case{kButtonLeft, 0, false, Drag::Orbit}, Case{kButtonLeft, kModShift, false, Drag::Orbit},
                        Case{kButtonLeft, 0, true, Drag::Move}, Case{kButtonLeft, kModShift, true, Drag::Rotate},
                        Case{kButtonLeft, kModControl, true, Drag::Scale}, Case{kButtonMiddle, 0, true, Drag::Pan},
                        Case{kButtonRight, 0, false, Drag::Look}}) {
    Gestures g;
    g.press(c.button, c.mods, vec2(0.0f), c.on_selected);
    EXPECT_EQ(g.move(vec2(20.0f, 0.0f)).mode, c.mode) << c.button << " " << c.mods << " " << c.on_selected;
    EXPECT_FALSE(g.release(c.button));
  }
}

TEST(ViewerGestures, OneGestureAtATime) {
  Gestures g;
  g.press(kButtonMiddle, 0, vec2(0.0f), false);
  g.press(kButtonLeft, 0, vec2(50.0f), true);  // ignored
  EXPECT_EQ(g.move(vec2(10.0f, 0.0f)).mode, Drag::Pan);
  EXPECT_FALSE(g.release(kButtonLeft));  // not the gesture's button
  EXPECT_TRUE(g.active());
  EXPECT_FALSE(g.release(kButtonMiddle));
  EXPECT_FALSE(g.active());
  EXPECT_EQ(g.move(vec2(30.0f, 0.0f)).mode, Drag::None);
  // A right click is no selection click.
  g.press(kButtonRight, 0, vec2(0.0f), false);
  EXPECT_FALSE(g.release(kButtonRight));
}

TEST(ViewerScreenshot, TimestampedNamesNeverOverwrite) {
  std::tm t{};
  t.tm_year = 2024 - 1900;
  t.tm_mon = 4;
  t.tm_mday = 1;
  t.tm_hour = 13;
  t.tm_min = 5;
  t.tm_sec = 7;
  std::set<std::filesystem::path> taken;
  auto exists = [&](const std::filesystem::path& p) { return taken.count(p) > 0; };
  const std::filesystem::path first = screenshot_name("shots", t, exists);
  EXPECT_EQ(first, std::filesystem::path("shots/octrace-20240501-130507.png"));
  taken.insert(first);
  const std::filesystem::path second = screenshot_name("shots", t, exists);
  EXPECT_EQ(second, std::filesystem::path("shots/octrace-20240501-130507-2.png"));
  taken.insert(second);
  EXPECT_EQ(screenshot_name("shots", t, exists), std::filesystem::path("shots/octrace-20240501-130507-3.png"));
}

}  // namespace
}  // namespace ot::viewer
