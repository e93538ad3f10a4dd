// What resets the viewer's accumulation (viewer/view_state.h): every change that alters
// the picture does, and nothing else does.
#include <gtest/gtest.h>

#include "viewer/view_state.h"
#include "viewer_test_util.h"

namespace ot::viewer {
namespace {

ViewState base() { return initial_state(test::spheres_scene(), AccelKind::Octree); }

TEST(ViewerState, InitialStateIsTheScene) {
  const Scene s = test::spheres_scene();
  const ViewState v = initial_state(s, AccelKind::Bvh);
  EXPECT_TRUE(same_camera(v.camera, s.camera));
  EXPECT_EQ(v.materials.size(), s.materials.size());
  EXPECT_EQ(v.transforms.size(), s.objects.size());
  EXPECT_EQ(v.accel, AccelKind::Bvh);
  EXPECT_EQ(v.max_depth, s.render.max_depth);
  EXPECT_EQ(v.target_spp, s.render.spp);
  EXPECT_EQ(v.selected, OT_NO_OBJECT);
}

TEST(ViewerState, NoChange) {
  const StateChange c = compare(base(), base());
  EXPECT_FALSE(c.any());
  EXPECT_FALSE(c.resets());
}

TEST(ViewerState, DisplayOnlyChangesKeepTheSamples) {
  ViewState w = base();
  w.tonemap = ToneMap::Aces;
  w.exposure = 1.5f;
  w.selected = 1;
  const StateChange c = compare(base(), w);
  EXPECT_TRUE(c.display);
  EXPECT_TRUE(c.any());
  EXPECT_FALSE(c.resets());
}

TEST(ViewerState, TheSamplesPerPixelViewKeepsTheSamples) {
  ViewState w = base();
  w.spp_view = true;
  const StateChange c = compare(base(), w);
  EXPECT_TRUE(c.display);
  EXPECT_FALSE(c.resets());
}

TEST(ViewerState, TheNoiseThresholdResets) {
  ViewState w = base();
  w.noise_threshold = 0.01f;
  const StateChange c = compare(base(), w);
  EXPECT_TRUE(c.adaptive);
  EXPECT_TRUE(c.resets());
  EXPECT_FALSE(c.display);
}

TEST(ViewerState, TargetSamplesKeepTheSamples) {
  ViewState w = base();
  w.target_spp = 3;
  const StateChange c = compare(base(), w);
  EXPECT_TRUE(c.target_spp);
  EXPECT_FALSE(c.resets());
}

TEST(ViewerState, EveryPictureChangeResets) {
  struct Case {
    const char* what;
    void (*edit)(ViewState&);
    bool StateChange::*flag;
  };
  const Case cases[] = {
      {"camera position", [](ViewState& v) { v.camera.position.x += 0.25f; }, &StateChange::camera},
      {"look-at point", [](ViewState& v) { v.camera.look_at.y -= 1.0f; }, &StateChange::camera},
      {"up vector", [](ViewState& v) { v.camera.up = vec3(0.0f, 0.0f, 1.0f); }, &StateChange::camera},
      {"field of view", [](ViewState& v) { v.camera.fov_y = 60.0f; }, &StateChange::camera},
      {"near clip", [](ViewState& v) { v.camera.near_clip = 0.5f; }, &StateChange::camera},
      {"background", [](ViewState& v) { v.background = vec3(0.2f); }, &StateChange::camera},
      {"albedo", [](ViewState& v) { v.materials[1].albedo.z = 0.9f; }, &StateChange::materials},
      {"emission", [](ViewState& v) { v.materials[2].emission = vec3(8.0f); }, &StateChange::materials},
      {"type", [](ViewState& v) { v.materials[0].type = MaterialType::Glass; }, &StateChange::materials},
      {"ior", [](ViewState& v) { v.materials[0].ior = 1.33f; }, &StateChange::materials},
      {"aperture", [](ViewState& v) { v.camera.aperture_radius = 0.05f; }, &StateChange::camera},
      {"focus distance", [](ViewState& v) { v.camera.focus_distance = 3.0f; }, &StateChange::camera},
      {"PBR roughness", [](ViewState& v) { v.materials[0].pbr.roughness = 0.25f; }, &StateChange::materials},
      {"PBR base colour", [](ViewState& v) { v.materials[0].pbr.base_color.w = 0.5f; }, &StateChange::materials},
      {"PBR clearcoat", [](ViewState& v) { v.materials[0].pbr.clearcoat = 1.0f; }, &StateChange::materials},
      {"environment intensity", [](ViewState& v) { v.env_intensity = 2.0f; }, &StateChange::environment},
      {"environment rotation", [](ViewState& v) { v.env_rotate_deg = 45.0f; }, &StateChange::environment},
      {"accelerator", [](ViewState& v) { v.accel = AccelKind::None; }, &StateChange::accel},
      {"max depth", [](ViewState& v) { v.max_depth = 2; }, &StateChange::max_depth},
  };
  for (const Case& k : cases) {
    ViewState w = base();
    k.edit(w);
    const StateChange c = compare(base(), w);
    EXPECT_TRUE(c.*(k.flag)) << k.what;
    EXPECT_TRUE(c.resets()) << k.what;
    EXPECT_FALSE(c.display) << k.what;
  }
}

TEST(ViewerState, MovedObjectsAreListed) {
  ViewState w = base();
  w.transforms[2].translate.x = 1.0f;
  w.transforms[0].rotate_deg.y = 15.0f;
  StateChange c = compare(base(), w);
  EXPECT_EQ(c.moved, (std::vector<std::size_t>{0, 2}));
  EXPECT_TRUE(c.resets());
  EXPECT_FALSE(c.camera || c.materials);
  w = base();
  w.transforms[1].scale = vec3(2.0f, 1.0f, 1.0f);
  c = compare(base(), w);
  EXPECT_EQ(c.moved, (std::vector<std::size_t>{1}));
}

TEST(ViewerState, CombinedChangesReportEachPart) {
  ViewState w = base();
  w.exposure = -1.0f;
  w.camera.fov_y = 30.0f;
  w.target_spp = 5000;
  const StateChange c = compare(base(), w);
  EXPECT_TRUE(c.display && c.camera && c.target_spp);
  EXPECT_TRUE(c.resets());
}

}  // namespace
}  // namespace ot::viewer
