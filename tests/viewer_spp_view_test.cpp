// The viewer's samples-per-pixel view (shaders/spp_view.glsl, compiled here as C++): black
// without samples, the ramp's ends at one sample and at the most, monotone and continuous
// in between, clamped beyond.
#include <gtest/gtest.h>

#include "shaders/glsl_cpp.h"

namespace ot::glsl {
namespace {
// clang-format off
struct SppView {
#include "shaders/spp_view.glsl"
};
// clang-format on

TEST(ViewerSppView, MapsTheSampleCountToTheRamp) {
  SppView k;
  EXPECT_EQ(k.spp_view_color(0.0f, 64.0f), vec3(0.0f));
  EXPECT_EQ(k.spp_view_color(1.0f, 64.0f), k.spp_view_stop(0));   // dark blue
  EXPECT_EQ(k.spp_view_color(64.0f, 64.0f), k.spp_view_stop(4));  // red
  EXPECT_EQ(k.spp_view_color(500.0f, 64.0f), k.spp_view_stop(4));
  EXPECT_EQ(k.spp_view_color(5.0f, 1.0f), k.spp_view_stop(4));  // one sample is the most: all red
  // Halfway in count is the middle stop (green); the position is linear in the count.
  const vec3 mid = k.spp_view_color(33.0f, 65.0f);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(mid[c], k.spp_view_stop(2)[c], 1e-6f);
  float previous = -1.0f;
  vec3 last = k.spp_view_color(1.0f, 1000.0f);
  for (int n = 1; n <= 1000; ++n) {
    const float t = k.spp_view_position(static_cast<float>(n), 1000.0f);
    EXPECT_GT(t, previous);
    previous = t;
    const vec3 col = k.spp_view_color(static_cast<float>(n), 1000.0f);
    EXPECT_LT(length(col - last), 0.02f) << n;  // no jumps between neighbouring counts
    last = col;
  }
}

}  // namespace
}  // namespace ot::glsl
