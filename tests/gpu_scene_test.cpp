// gpu_scene.cpp: degenerate triangles become unhittable and are counted, vertex normals
// survive packing, the light table is a proper CDF by power.
#include <gtest/gtest.h>

#include "core/error.h"
#include "scene/gpu_scene.h"
#include "shaders/kernels.h"
#include "support/test_scenes.h"

namespace ot {
namespace {

TEST(GpuScene, DegenerateTrianglesAreCountedAndUnhittable) {
  Scene soup = test::degenerate_soup_scene(1000, 1);
  GpuScene gpu = build_gpu_scene(soup);
  // Kinds 0-5 of every 10 are degenerate (see test_scenes.cpp).
  EXPECT_EQ(gpu.degenerate, 600u);
  for (std::uint32_t i = 0; i < gpu.triangles.size(); ++i) {
    bool degenerate = i % 10 < 6;
    EXPECT_EQ(gpu.valid_prim(i), !degenerate) << i;
    if (degenerate) {
      EXPECT_EQ(gpu.triangles[i].e1, vec3(0.0f));
      EXPECT_TRUE(finite(gpu.triangles[i].v0));
    }
  }
}

TEST(GpuScene, NormalsRoundTrip) {
  glsl::Functions f;
  uint state = f.rng_init(1u, 1u, 1u);
  for (int i = 0; i < 10000; ++i) {
    vec3 n = f.sample_uniform_sphere(f.rng_next2(state));
    vec3 back = f.oct_decode(f.oct_encode(n));
    EXPECT_GT(glm::dot(n, back), 0.99999f) << n.x << " " << n.y << " " << n.z;
  }
  for (vec3 n : {vec3(0, 0, 1), vec3(0, 0, -1), vec3(1, 0, 0), vec3(0, -1, 0)}) {
    EXPECT_GT(glm::dot(n, f.oct_decode(f.oct_encode(n))), 0.99999f);
  }
}

TEST(GpuScene, LightsByPower) {
  Scene s = test::scene_from_json(R"({"camera": {"position": [0, 0, 5], "look_at": [0, 0, 0]},
    "materials": {"dim": {"emission": [1, 1, 1]}, "bright": {"emission": [3, 3, 3]}, "plain": {}},
    "objects": [
      {"type": "quad", "origin": [0, 0, 0], "edge_u": [1, 0, 0], "edge_v": [0, 1, 0], "material": "dim"},
      {"type": "quad", "origin": [0, 0, 1], "edge_u": [1, 0, 0], "edge_v": [0, 1, 0], "material": "plain"},
      {"type": "sphere", "center": [0, 3, 0], "radius": 0.5, "material": "bright"}]})");
  GpuScene gpu = build_gpu_scene(s);
  ASSERT_EQ(gpu.lights.size(), 3u);  // two triangles of the dim quad and the sphere
  double quad = 1.0, sphere = 3.0 * 4.0 * M_PI * 0.25;
  EXPECT_NEAR(gpu.light_power, quad + sphere, 1e-4);
  EXPECT_NEAR(gpu.lights[0].cdf, 0.5 * quad / (quad + sphere), 1e-6);
  EXPECT_NEAR(gpu.lights[1].cdf, quad / (quad + sphere), 1e-6);
  EXPECT_EQ(gpu.lights[2].cdf, 1.0f);
  EXPECT_EQ(gpu.lights[2].prim, 4u);  // spheres follow the 4 triangles
}

// A light's power weighs its emission by luminance (Rec. 709: 0.2126 R + 0.7152 G + 0.0722 B).
TEST(GpuScene, LightPowerWeighsColoursByLuminance) {
  Scene s = test::scene_from_json(R"({"camera": {"position": [0, 0, 5], "look_at": [0, 0, 0]},
    "materials": {"red": {"emission": [1, 0, 0]}, "blue": {"emission": [0, 0, 1]}},
    "objects": [
      {"type": "quad", "origin": [0, 0, 0], "edge_u": [1, 0, 0], "edge_v": [0, 1, 0], "material": "red"},
      {"type": "quad", "origin": [0, 0, 1], "edge_u": [1, 0, 0], "edge_v": [0, 1, 0], "material": "blue"}]})");
  GpuScene gpu = build_gpu_scene(s);
  ASSERT_EQ(gpu.lights.size(), 4u);
  EXPECT_NEAR(gpu.light_power, 0.2126 + 0.0722, 1e-6);
  EXPECT_NEAR(gpu.lights[1].cdf, 0.2126 / (0.2126 + 0.0722), 1e-6);
}

TEST(GpuScene, LightPowerBeyondSinglePrecisionIsAnError) {
  // 1e30 of emission over 2e10 of area: light sampling's total would be inf, every sample NaN.
  Scene s = test::scene_from_json(R"({"camera": {"position": [0, 0, 5], "look_at": [0, 0, 0]},
    "materials": {"sun": {"emission": [1e30, 1e30, 1e30]}}, "objects": [
      {"type": "quad", "origin": [0, 0, 0], "edge_u": [2e5, 0, 0], "edge_v": [0, 2e5, 0], "material": "sun"}]})");
  try {
    build_gpu_scene(s);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("the lights' total power"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ot
