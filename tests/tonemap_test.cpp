// The display's tone curve (shaders/tonemap.glsl, compiled here as C++) against the one
// that writes PNGs (image/image.cpp): the window shows what `P` saves.
#include <gtest/gtest.h>

#include <random>

#include "image/image.h"
#include "shaders/glsl_cpp.h"

namespace ot::glsl {
namespace {
// clang-format off
struct Tonemap {
#include "shaders/tonemap.glsl"
};
// clang-format on

TEST(ViewerTonemap, MatchesThePngWriter) {
  static_assert(OT_TONEMAP_CLAMP == static_cast<uint>(ToneMap::Clamp));
  static_assert(OT_TONEMAP_ACES == static_cast<uint>(ToneMap::Aces));
  static_assert(OT_TONEMAP_REINHARD == static_cast<uint>(ToneMap::Reinhard));
  Tonemap k;
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> value(0.0f, 4.0f), ev(-3.0f, 3.0f);
  for (ToneMap curve : {ToneMap::Clamp, ToneMap::Aces, ToneMap::Reinhard}) {
    for (int i = 0; i < 2000; ++i) {
      const vec3 c(value(rng), value(rng), value(rng));
      const float e = i % 4 == 0 ? 0.0f : ev(rng);
      const vec3 want = ot::tonemap(c, curve, e);
      const vec3 got = k.tonemap_curve(c, static_cast<uint>(curve), e);
      for (int j = 0; j < 3; ++j) {
        ASSERT_NEAR(got[j], want[j], 1e-6f) << tonemap_name(curve) << " " << c[j] << " " << e;
        ASSERT_NEAR(k.srgb_encode(got[j]), ot::linear_to_srgb(want[j]), 1e-6f);
      }
    }
  }
  // Image through the PNG path: 8-bit values agree exactly.
  Image img(3, 1);
  img.pixels = {vec3(0.001f), vec3(0.5f, 0.25f, 2.0f), vec3(0.9f)};
  const std::vector<std::uint8_t> srgb = to_srgb8(img, ToneMap::Reinhard, 0.5f);
  for (std::size_t p = 0; p < img.pixels.size(); ++p) {
    const vec3 s = k.srgb_encode3(k.tonemap_curve(img.pixels[p], OT_TONEMAP_REINHARD, 0.5f));
    for (int j = 0; j < 3; ++j) EXPECT_EQ(std::lround(255.0f * s[j]), srgb[3 * p + j]);
  }
}

}  // namespace
}  // namespace ot::glsl
