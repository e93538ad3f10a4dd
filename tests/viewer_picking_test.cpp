// Picking (viewer/picking.h): a click selects the object the image shows under the
// cursor, through every accelerator alike.
#include <gtest/gtest.h>

#include "viewer/picking.h"
#include "viewer_test_util.h"

namespace ot::viewer {
namespace {

std::uint32_t pick_object(const Scene& s, AccelKind kind, int w, int h, vec2 pos) {
  const GpuScene gpu = build_gpu_scene(s);
  const Accel accel = build_accel(kind, gpu);
  const CpuTracer tracer(gpu, accel);
  return pick(tracer, gpu, pixel_ray(s, gpu, w, h, pos)).object;
}

TEST(ViewerPicking, RayThroughTheImageCentreFollowsTheView) {
  const Scene s = test::spheres_scene();
  const GpuScene gpu = build_gpu_scene(s);
  const gpu::RayQuery r = pixel_ray(s, gpu, 200, 100, vec2(100.0f, 50.0f));
  EXPECT_EQ(r.origin, s.camera.position);
  EXPECT_NEAR(r.dir.z, -1.0f, 1e-6f);
  EXPECT_NEAR(glm::length(r.dir), 1.0f, 1e-6f);
}

TEST(ViewerPicking, PrimitivesMapToTheirObjects) {
  const Scene s = test::spheres_scene();
  const GpuScene gpu = build_gpu_scene(s);
  ASSERT_EQ(gpu.triangles.size(), 2u);  // the wall quad
  EXPECT_EQ(prim_object(gpu, 0), 0u);
  EXPECT_EQ(prim_object(gpu, 1), 0u);
  EXPECT_EQ(prim_object(gpu, 2), 1u);  // first sphere
  EXPECT_EQ(prim_object(gpu, 3), 2u);
  EXPECT_EQ(prim_object(gpu, 4), OT_NO_OBJECT);
}

TEST(ViewerPicking, SelectsWhatIsUnderTheCursor) {
  const Scene s = test::spheres_scene();
  const int w = 320, h = 240;
  for (AccelKind kind : {AccelKind::None, AccelKind::Octree, AccelKind::Bvh}) {
    SCOPED_TRACE(std::string(accel_name(kind)));
    EXPECT_EQ(pick_object(s, kind, w, h, test::project(s, w, h, vec3(-1.0f, 0.0f, 0.0f))), 1u);
    EXPECT_EQ(pick_object(s, kind, w, h, test::project(s, w, h, vec3(1.2f, 0.3f, 0.5f))), 2u);
    // Between the spheres, the wall; at the image corner, past the wall, nothing.
    EXPECT_EQ(pick_object(s, kind, w, h, test::project(s, w, h, vec3(0.1f, -0.9f, -1.0f))), 0u);
    EXPECT_EQ(pick_object(s, kind, w, h, vec2(0.5f, 0.5f)), OT_NO_OBJECT);
  }
}

TEST(ViewerPicking, HitPointLiesOnTheSurface) {
  const Scene s = test::spheres_scene();
  const GpuScene gpu = build_gpu_scene(s);
  const Accel accel = build_accel(AccelKind::Octree, gpu);
  const CpuTracer tracer(gpu, accel);
  const vec2 at = test::project(s, 320, 240, vec3(-1.1f, 0.2f, 0.4f));
  const Pick p = pick(tracer, gpu, pixel_ray(s, gpu, 320, 240, at));
  ASSERT_TRUE(p.hit());
  EXPECT_EQ(p.object, 1u);
  EXPECT_NEAR(glm::length(p.point - vec3(-1.0f, 0.0f, 0.0f)), 0.5f, 1e-4f);
  EXPECT_GT(p.point.z, 0.0f);  // the front of the sphere, the side the camera sees
}

// Over a grid of pixels of the default scene, every accelerator picks the same object.
TEST(ViewerPicking, AcceleratorsAgreeOnTheCornellBox) {
  const Scene s = test::scene_from_json(R"({"camera": {"position": [278, 273, -800], "look_at": [278, 273, 0]},
    "materials": {"m": {}},
    "objects": [{"type": "quad", "origin": [0, 0, 0], "edge_u": [0, 0, 559.2], "edge_v": [556, 0, 0], "material": "m"},
      {"type": "quad", "origin": [0, 0, 559.2], "edge_u": [0, 548.8, 0], "edge_v": [556, 0, 0], "material": "m"},
      {"type": "mesh", "file": "../assets/models/bunny/bunny_336.obj", "material": "m",
       "transform": {"scale": 110, "rotate_deg": [0, 200, 0], "translate": [278, 107.7, 280]}}]})");
  const GpuScene gpu = build_gpu_scene(s);
  const Accel none = build_accel(AccelKind::None, gpu), octree = build_accel(AccelKind::Octree, gpu),
              bvh = build_accel(AccelKind::Bvh, gpu);
  const CpuTracer tn(gpu, none), to(gpu, octree), tb(gpu, bvh);
  int bunny = 0;
  for (int y = 0; y < 60; ++y) {
    for (int x = 0; x < 60; ++x) {
      const gpu::RayQuery r = pixel_ray(s, gpu, 60, 60, vec2(x + 0.5f, y + 0.5f));
      const std::uint32_t want = pick(tn, gpu, r).object;
      ASSERT_EQ(pick(to, gpu, r).object, want) << x << "," << y;
      ASSERT_EQ(pick(tb, gpu, r).object, want) << x << "," << y;
      bunny += want == 2u;
    }
  }
  EXPECT_GT(bunny, 60);  // the bunny covers part of the grid
}

}  // namespace
}  // namespace ot::viewer
