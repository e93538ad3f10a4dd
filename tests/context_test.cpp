// gpu/context.h: several headless contexts may live in one process (a render job makes its
// own beside the caller's); when one goes, the others stay usable.
#include <gtest/gtest.h>

#include "gpu_fixture.h"
#include "support/test_scenes.h"

namespace ot {
namespace {

TEST(Context, ASecondContextLeavesTheFirstUsable) {
  Scene s = test::scene_from_json(R"({"camera": {"position": [0, 0, 3], "look_at": [0, 0, 0]},
    "render": {"width": 16, "height": 16, "max_depth": 1},
    "materials": {"m": {"albedo": [0.5, 0.5, 0.5]}, "light": {"emission": [1, 1, 1]}},
    "objects": [{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "m"},
                {"type": "sphere", "center": [1.5, 1.5, 1.5], "radius": 0.5, "material": "light"}]})");
  const std::string renderer = test::gl().info().renderer;
  Image before = test::render(s, AccelKind::Octree, 1);
  {
    gpu::HeadlessContext second;
    EXPECT_EQ(second.info().renderer, renderer);
  }
  // The first context is current again and its display alive: the same render works.
  Image after = test::render(s, AccelKind::Octree, 1);
  EXPECT_GT(test::region_stats(after, 0, 0, after.width, after.height).mean, 0.0);
  EXPECT_EQ(after.pixels, before.pixels);
}

}  // namespace
}  // namespace ot
