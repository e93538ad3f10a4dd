// Textures: image/texture.cpp's decoding, mip chains and packing through texture.glsl's
// C++ compilation. Known texels land where uv says (glTF's top-left origin), sRGB is
// decoded before filtering, the three wrap modes and KHR_texture_transform hold, mip
// levels are the box-filtered averages (odd sizes too, sRGB averaged in linear), lod
// picks and blends levels, byte counts add up, EXR and HDR files are linear floats packed
// as halves, and bad input is an ot::Error naming it.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <stb_image_write.h>

#include <fstream>
#include <glm/gtc/matrix_transform.hpp>

#include "core/error.h"
#include "image/image.h"
#include "image/texture.h"
#include "scene/material_kernels.h"
#include "support/error_message.h"

namespace ot {
namespace {

using glsl::TextureKernel;
using glsl::vec2;
using glsl::vec4;
using u8 = std::uint8_t;

TextureImage image_of(int w, int h, const std::vector<u8>& rgba, bool srgb = false,
                      std::uint32_t wrap = OT_WRAP_REPEAT) {
  TextureImage t;
  t.name = "test.png";
  t.width = w;
  t.height = h;
  t.rgba = rgba;
  t.srgb = srgb;
  t.wrap_s = t.wrap_t = wrap;
  return t;
}

// A texture whose texel x of a row has red byte values[x] (green, blue 0, alpha 255).
TextureImage row_of(const std::vector<u8>& values, std::uint32_t wrap, bool srgb = false) {
  std::vector<u8> rgba;
  for (u8 v : values) rgba.insert(rgba.end(), {v, 0, 0, 255});
  return image_of(static_cast<int>(values.size()), 1, rgba, srgb, wrap);
}

struct Packed {
  TexturePack pack;
  TextureKernel k;
  explicit Packed(const std::vector<TextureImage>& images) : pack(pack_textures(images)) {
    k.texels = pack.texels;
    k.textures = pack.textures;
  }
  vec4 at(vec2 uv, float lod = 0.0f, unsigned index = 0) { return k.tex_sample_lod(index, uv, lod); }
};

TEST(Texture, UvOriginIsTheImagesTopLeft) {
  // Top row: red, green; bottom row: blue, white.
  Packed p({image_of(2, 2, {255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255, 255, 255, 255, 255})});
  EXPECT_EQ(p.at(vec2(0.25f, 0.25f)), vec4(1, 0, 0, 1));
  EXPECT_EQ(p.at(vec2(0.75f, 0.25f)), vec4(0, 1, 0, 1));
  EXPECT_EQ(p.at(vec2(0.25f, 0.75f)), vec4(0, 0, 1, 1));
  EXPECT_EQ(p.at(vec2(0.75f, 0.75f)), vec4(1, 1, 1, 1));
  // Halfway between the two top texels: their mean.
  EXPECT_NEAR(p.at(vec2(0.5f, 0.25f)).x, 0.5f, 1e-6f);
  EXPECT_NEAR(p.at(vec2(0.5f, 0.25f)).y, 0.5f, 1e-6f);
}

TEST(Texture, SrgbIsDecodedBeforeFiltering) {
  Packed srgb({row_of({128, 0, 255, 0}, OT_WRAP_CLAMP, true)});
  EXPECT_NEAR(srgb.at(vec2(0.125f, 0.5f)).x, 0.21586f, 1e-5f);  // sRGB 128 is 0.2159 linear
  EXPECT_NEAR(srgb.at(vec2(0.625f, 0.5f)).x, 1.0f, 1e-6f);
  EXPECT_NEAR(srgb.at(vec2(0.75f, 0.5f)).x, 0.5f, 1e-6f);  // between 255 and 0: half, in linear
  EXPECT_EQ(srgb.at(vec2(0.125f, 0.5f)).w, 1.0f);          // alpha stays linear
  Packed linear({row_of({128, 0, 255, 0}, OT_WRAP_CLAMP, false)});
  EXPECT_NEAR(linear.at(vec2(0.125f, 0.5f)).x, 128.0f / 255.0f, 1e-6f);
  EXPECT_NEAR(srgb_encode(srgb_decode(0.3f)), 0.3f, 1e-6f);
}

TEST(Texture, WrapModes) {
  const std::vector<u8> values = {0, 80, 160, 240};
  const auto red = [](Packed& p, float u) { return std::lround(p.at(vec2(u, 0.5f)).x * 255.0f); };
  Packed repeat({row_of(values, OT_WRAP_REPEAT)}), clamp({row_of(values, OT_WRAP_CLAMP)}),
      mirror({row_of(values, OT_WRAP_MIRROR)});
  // Texel centres one period away, and beyond the edges.
  EXPECT_EQ(red(repeat, 1.125f), 0);
  EXPECT_EQ(red(repeat, -0.125f), 240);
  EXPECT_EQ(red(repeat, -3.375f), 160);
  EXPECT_EQ(red(clamp, 1.3f), 240);
  EXPECT_EQ(red(clamp, -7.0f), 0);
  EXPECT_EQ(red(mirror, 1.125f), 240);
  EXPECT_EQ(red(mirror, 1.375f), 160);
  EXPECT_EQ(red(mirror, -0.125f), 0);
  EXPECT_EQ(red(mirror, 2.125f), 0);
  // On the seam u = 0: repeat blends the last and first texels, clamp keeps the first.
  EXPECT_EQ(red(repeat, 0.0f), 120);
  EXPECT_EQ(red(clamp, 0.0f), 0);
  EXPECT_EQ(red(mirror, 0.0f), 0);
  // Far away and not a number stay in range.
  EXPECT_TRUE(std::isfinite(repeat.at(vec2(1e20f, std::nanf(""))).x));
}

TEST(Texture, TransformMatchesTheExtensionsMatrices) {
  // KHR_texture_transform: T(offset) R(rotation) S(scale), with R = [cos sin; -sin cos].
  const vec2 offset(0.5f, -0.25f), scale(2.0f, 0.5f);
  const float rotation = 0.7f;
  glm::mat3 t(1.0f), r(1.0f), s(1.0f);
  t[2] = glm::vec3(offset, 1.0f);
  r[0] = glm::vec3(std::cos(rotation), -std::sin(rotation), 0.0f);  // columns
  r[1] = glm::vec3(std::sin(rotation), std::cos(rotation), 0.0f);
  s[0][0] = scale.x;
  s[1][1] = scale.y;
  TextureKernel k;
  for (vec2 uv : {vec2(0.0f), vec2(1.0f, 0.0f), vec2(0.3f, 0.8f), vec2(-2.0f, 5.0f)}) {
    glm::vec3 expect = t * r * s * glm::vec3(uv, 1.0f);
    vec2 got = k.tex_transform_uv(uv, offset, rotation, scale);
    EXPECT_NEAR(got.x, expect.x, 1e-5f);
    EXPECT_NEAR(got.y, expect.y, 1e-5f);
  }
  // Through a TextureRef: offset by half a texture moves the left texel to the right.
  Packed p({row_of({10, 200}, OT_WRAP_REPEAT)});
  gpu::TextureRef ref{0u, 0.0f, vec2(0.5f, 0.0f), vec2(1.0f), 0u, 0u};
  EXPECT_EQ(std::lround(p.k.tex_sample(ref, vec2(0.25f, 0.5f), 0.0f, vec4(0.0f)).x * 255.0f), 200);
  gpu::TextureRef none{OT_NO_TEXTURE, 0.0f, vec2(0.0f), vec2(1.0f), 0u, 0u};
  EXPECT_EQ(p.k.tex_sample(none, vec2(0.25f, 0.5f), 0.0f, vec4(0.1f)), vec4(0.1f));
}

TEST(Texture, MipLevelsAreBoxFilteredAverages) {
  std::vector<u8> rgba;
  for (int i = 0; i < 16; ++i) rgba.insert(rgba.end(), {u8(i * 16), u8(255 - i * 16), 0, 255});
  auto levels = build_mip_chain(image_of(4, 4, rgba));
  ASSERT_EQ(levels.size(), 3u);
  ASSERT_EQ(levels[1].size(), 16u);
  ASSERT_EQ(levels[2].size(), 4u);
  // Level 1 texel (1, 0) averages texels (2, 0), (3, 0), (2, 1), (3, 1): red 2, 3, 6, 7 x 16.
  EXPECT_EQ(levels[1][4], std::lround((2 + 3 + 6 + 7) * 16 / 4.0));
  EXPECT_EQ(levels[2][0], std::lround(7.5 * 16));  // the mean of all 16
  EXPECT_EQ(levels[2][1], std::lround(255 - 7.5 * 16));
  // sRGB: black and white average to linear 0.5, sRGB 188, not 128.
  auto srgb = build_mip_chain(image_of(2, 1, {0, 0, 0, 0, 255, 255, 255, 255}, true));
  EXPECT_EQ(srgb[1][0], 188);
  EXPECT_EQ(srgb[1][3], 128);  // alpha is averaged as it is
  // Odd sizes: 3 x 1 goes to 1 x 1, the mean of all three; 5 x 1 to 2 x 1 weighs the middle
  // texel half to each side.
  EXPECT_EQ(build_mip_chain(row_of({0, 90, 180}, OT_WRAP_REPEAT))[1][0], 90);
  auto five = build_mip_chain(row_of({0, 50, 100, 150, 250}, OT_WRAP_REPEAT));
  EXPECT_EQ(five[1][0], std::lround((0 + 50 + 0.5 * 100) / 2.5));
  EXPECT_EQ(five[1][4], std::lround((0.5 * 100 + 150 + 250) / 2.5));
}

TEST(Texture, LodPicksAndBlendsLevels) {
  std::vector<u8> rgba(4 * 4 * 4, 255);
  for (int i = 0; i < 16; ++i) rgba[i * 4] = i < 8 ? 0 : 255;  // top half black in red
  Packed p({image_of(4, 4, rgba)});
  EXPECT_EQ(p.k.textures[0].levels, 3u);
  EXPECT_EQ(p.at(vec2(0.3f, 0.25f), 0.0f).x, 0.0f);
  EXPECT_NEAR(p.at(vec2(0.3f, 0.25f), 2.0f).x, 128.0f / 255.0f, 1e-6f);  // the 1 x 1 level
  EXPECT_NEAR(p.at(vec2(0.3f, 0.25f), 7.0f).x, 128.0f / 255.0f, 1e-6f);  // clamped to the chain
  EXPECT_NEAR(p.at(vec2(0.3f, 0.25f), 1.5f).x, 0.5f * (p.at(vec2(0.3f, 0.25f), 1.0f).x + 128.0f / 255.0f), 1e-6f);
}

TEST(Texture, PackReportsItsBytes) {
  std::vector<u8> a(4 * 4 * 4, 7), b(3 * 5 * 4, 9);
  TexturePack pack = pack_textures({image_of(4, 4, a), image_of(3, 5, b, true)});
  ASSERT_EQ(pack.textures.size(), 2u);
  // 4 x 4, 2 x 2, 1 x 1 = 21 texels; 3 x 5, 1 x 2, 1 x 1 = 18.
  EXPECT_EQ(pack.textures[1].offset, 21u);
  EXPECT_EQ(pack.texels.size(), 39u);
  EXPECT_EQ(pack.bytes(), 39u * 4 + 2 * sizeof(gpu::TextureDesc));
  EXPECT_EQ(pack.textures[1].flags, OT_TEXTURE_SRGB);
  EXPECT_EQ(pack.texels[21], 0x09090909u);
}

TEST(Texture, BadInputIsAnErrorNamingIt) {
  std::vector<u8> big(64 * 64 * 4, 1);
  TextureImage a = image_of(64, 64, big);
  a.name = "first.png";
  TextureImage b = a;
  b.name = "second.jpg";
  std::string e = test::error_message([&] { pack_textures({a, b}, 30000); });
  EXPECT_NE(e.find("second.jpg"), std::string::npos) << e;
  EXPECT_NE(e.find("limit"), std::string::npos) << e;
  TextureImage wide = image_of(kMaxTextureSize + 1, 1, std::vector<u8>((kMaxTextureSize + 1) * 4, 0));
  EXPECT_NE(test::error_message([&] { pack_textures({wide}); }).find("larger than"), std::string::npos);
  EXPECT_NE(test::error_message([&] { pack_textures({image_of(0, 0, {})}); }).find("empty"), std::string::npos);
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "octrace_texture_test";
  std::filesystem::create_directories(dir);
  EXPECT_NE(test::error_message([&] { read_texture(dir / "missing.png", true); }).find("missing.png"),
            std::string::npos);
  std::ofstream(dir / "corrupt.jpg") << "not a jpeg";
  EXPECT_NE(test::error_message([&] { read_texture(dir / "corrupt.jpg", true); }).find("corrupt.jpg"),
            std::string::npos);
  const std::vector<std::uint8_t> junk = {1, 2, 3};
  EXPECT_NE(test::error_message([&] { decode_texture(junk, "model.glb: image 2", false); }).find("model.glb: image 2"),
            std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST(Texture, ReadsPngAndJpegFiles) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "octrace_texture_read";
  std::filesystem::create_directories(dir);
  std::vector<u8> rgb(8 * 4 * 3);
  for (std::size_t i = 0; i < rgb.size(); ++i) rgb[i] = i % 3 == 0 ? 200 : 40;  // reddish
  ASSERT_TRUE(stbi_write_png((dir / "t.png").c_str(), 8, 4, 3, rgb.data(), 8 * 3));
  ASSERT_TRUE(stbi_write_jpg((dir / "t.jpg").c_str(), 8, 4, 3, rgb.data(), 95));
  for (const char* name : {"t.png", "t.jpg"}) {
    TextureImage t = read_texture(dir / name, true);
    EXPECT_EQ(t.width, 8);
    EXPECT_EQ(t.height, 4);
    EXPECT_NEAR(t.rgba[0], 200, 6) << name;
    EXPECT_NEAR(t.rgba[1], 40, 6) << name;
    EXPECT_EQ(t.rgba[3], 255) << name;  // opaque alpha added
  }
  std::filesystem::remove_all(dir);
}

// EXR (through read_exr) and Radiance HDR (through stb) files are float textures: linear,
// not sRGB even when asked, values above 1 kept.
TEST(Texture, ReadsExrAndHdrFilesAsLinearFloats) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "octrace_texture_float";
  std::filesystem::create_directories(dir);
  Image img(3, 2);
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 3; ++x) img.at(x, y) = vec3(0.25f * float(x + 1), 3.5f * float(y), 0.125f);
  write_image(dir / "t.exr", img);
  std::vector<float> rgb;
  for (const vec3& p : img.pixels) rgb.insert(rgb.end(), {p.x, p.y, p.z});
  ASSERT_TRUE(stbi_write_hdr((dir / "t.hdr").c_str(), 3, 2, 3, rgb.data()));
  for (const char* name : {"t.exr", "t.hdr"}) {
    TextureImage t = read_texture(dir / name, true);
    ASSERT_TRUE(t.is_float()) << name;
    EXPECT_TRUE(t.rgba.empty()) << name;
    EXPECT_FALSE(t.srgb) << name;
    ASSERT_EQ(t.width, 3);
    ASSERT_EQ(t.height, 2);
    const float* last = &t.rgba_float[(1 * 3 + 2) * 4];                   // texel (2, 1)
    const float tolerance = std::string(name) == "t.exr" ? 0.0f : 0.02f;  // RGBE keeps 8 bits of mantissa
    EXPECT_NEAR(last[0], 0.75f, tolerance * 0.75f) << name;
    EXPECT_NEAR(last[1], 3.5f, tolerance * 3.5f) << name;
    EXPECT_NEAR(last[2], 0.125f, tolerance) << name;
    EXPECT_EQ(last[3], 1.0f) << name;
  }
  // Bad EXR files are errors naming them; one larger than the limit is refused before its pixels are read.
  std::ofstream(dir / "corrupt.exr") << "not an EXR";
  EXPECT_NE(test::error_message([&] { read_texture(dir / "corrupt.exr", false); }).find("corrupt.exr: cannot read EXR"),
            std::string::npos);
  EXPECT_NE(test::error_message([&] { read_texture(dir / "missing.exr", false); }).find("missing.exr: cannot read EXR"),
            std::string::npos);
  write_image(dir / "wide.exr", Image(kMaxTextureSize + 1, 1));
  const std::string wide = test::error_message([&] { read_texture(dir / "wide.exr", false); });
  EXPECT_NE(wide.find(fmt::format("wide.exr: image is {}x1, larger than {}", kMaxTextureSize + 1, kMaxTextureSize)),
            std::string::npos)
      << wide;
  std::filesystem::remove_all(dir);
}

// Float texels are packed as RGBA16F (two words each), read back linear whatever the sRGB
// flag, averaged by the same box filter, and clamped to half's range.
TEST(Texture, FloatTexturesArePackedAsHalves) {
  TextureImage f;
  f.name = "test.exr";
  f.width = 2;
  f.height = 1;
  f.srgb = true;  // ignored for floats
  f.wrap_s = f.wrap_t = OT_WRAP_CLAMP;
  f.rgba_float = {0.25f, 3.5f, 0.0f, 1.0f, 10.0f, 1e6f, -2.0f, std::nanf("")};
  std::vector<u8> a(4 * 4 * 4, 7);
  Packed p({image_of(4, 4, a), f});
  ASSERT_EQ(p.pack.textures.size(), 2u);
  EXPECT_EQ(p.pack.textures[1].flags, OT_TEXTURE_HALF);
  EXPECT_EQ(p.pack.textures[1].offset, 21u);              // after 21 RGBA8 texels
  EXPECT_EQ(p.pack.texels.size(), 21u + 2u * (2u + 1u));  // levels 2 x 1 and 1 x 1, two words a texel
  EXPECT_EQ(p.pack.bytes(), p.pack.texels.size() * 4 + 2 * sizeof(gpu::TextureDesc));
  EXPECT_EQ(p.at(vec2(0.25f, 0.5f), 0.0f, 1), vec4(0.25f, 3.5f, 0.0f, 1.0f));
  EXPECT_EQ(p.at(vec2(0.75f, 0.5f), 0.0f, 1), vec4(10.0f, 65504.0f, 0.0f, 0.0f));  // clamped; NaN is 0
  const vec4 mean = p.at(vec2(0.5f, 0.5f), 1.0f, 1);                               // level 1: the box average
  EXPECT_NEAR(mean.x, 5.125f, 1e-3f);
  EXPECT_NEAR(p.at(vec2(0.25f, 0.5f), 0.0f, 0).x, 7.0f / 255.0f, 1e-6f);  // the RGBA8 texture before it is unchanged
  const auto levels = build_float_mip_chain(f);
  ASSERT_EQ(levels.size(), 2u);
  EXPECT_FLOAT_EQ(levels[1][0], 5.125f);
  EXPECT_NE(test::error_message([&] { build_mip_chain(f); }).find("test.exr"), std::string::npos);
}

}  // namespace
}  // namespace ot
