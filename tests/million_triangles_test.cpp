// Scenes of a million triangles: the full 871k-triangle dragon loads, builds both
// accelerators within their limits, fits the GPU's buffers, and renders the same picture
// with the octree and the BVH.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <chrono>

#include "gpu_fixture.h"
#include "support/test_scenes.h"

namespace ot {
namespace {

TEST(Scale, FullDragonRendersWithBothAccelerators) {
  test::asset("dragon/dragon_vrip.ply.gz");
  auto start = std::chrono::steady_clock::now();
  Scene s = test::scene_from_json(R"({"camera": {"position": [0, 0.12, 0.45], "look_at": [0, 0.12, 0]},
    "render": {"width": 48, "height": 48, "max_depth": 3},
    "materials": {"m": {"albedo": [0.7, 0.7, 0.7]}, "sky": {"emission": [1, 1, 1]}},
    "objects": [{"type": "mesh", "file": "../assets/models/dragon/dragon_vrip.ply.gz", "material": "m"},
                {"type": "sphere", "center": [0, 2, 2], "radius": 1, "material": "sky"}]})");
  double load = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(s.triangles().size(), 871414u);
  RecordProperty("load_seconds", fmt::format("{:.2f}", load));
  Image octree = test::render(s, AccelKind::Octree, 2), bvh = test::render(s, AccelKind::Bvh, 2);
  EXPECT_EQ(octree.pixels, bvh.pixels);  // same hits, same samples
  double sum = 0.0;
  for (const vec3& p : octree.pixels) sum += static_cast<double>(p.x);
  EXPECT_GT(sum, 0.0) << "a black image";
}

}  // namespace
}  // namespace ot
