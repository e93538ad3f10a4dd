// image.cpp: tone mapping and sRGB, and the three writers read back exactly (PFM, EXR)
// or as expected (PNG); writes are atomic and refuse unknown formats; extensions are
// compared lower-cased.
#include <gtest/gtest.h>
#include <stb_image.h>

#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "image/image.h"

namespace ot {
namespace {

std::filesystem::path temp(const char* name) { return std::filesystem::temp_directory_path() / name; }

Image gradient() {
  Image img(7, 5);
  for (int y = 0; y < 5; ++y) {
    for (int x = 0; x < 7; ++x) img.at(x, y) = vec3(x * 0.25f, y * 0.5f, 3.5f - x - y);
  }
  return img;
}

TEST(Image, ToneMapping) {
  EXPECT_EQ(tonemap(vec3(0.5f, 2.0f, -1.0f), ToneMap::Clamp, 0.0f), vec3(0.5f, 1.0f, 0.0f));
  EXPECT_EQ(tonemap(vec3(0.25f), ToneMap::Clamp, 1.0f), vec3(0.5f));  // +1 EV doubles
  EXPECT_FLOAT_EQ(tonemap(vec3(1.0f), ToneMap::Reinhard, 0.0f).x, 0.5f);
  float aces = tonemap(vec3(1.0f), ToneMap::Aces, 0.0f).x;
  EXPECT_GT(aces, 0.7f);
  EXPECT_LT(aces, 0.9f);
  EXPECT_LT(tonemap(vec3(100.0f), ToneMap::Aces, 0.0f).x, 1.0001f);
  EXPECT_NEAR(linear_to_srgb(0.5f), 0.7354f, 1e-4f);
  EXPECT_FLOAT_EQ(linear_to_srgb(0.0f), 0.0f);
  EXPECT_NEAR(linear_to_srgb(1.0f), 1.0f, 1e-6f);
  EXPECT_THROW(parse_tonemap("filmic"), Error);
}

TEST(Image, PfmRoundTripIsExactAndBottomUp) {
  Image img = gradient();
  write_image(temp("octrace-test.pfm"), img);
  Image back = read_pfm(temp("octrace-test.pfm"));
  ASSERT_EQ(back.width, 7);
  ASSERT_EQ(back.height, 5);
  EXPECT_EQ(back.pixels, img.pixels);
  // The first row stored in the file is the image's bottom row.
  std::ifstream in(temp("octrace-test.pfm"), std::ios::binary);
  std::string magic, scale;
  int w, h;
  in >> magic >> w >> h >> scale;
  in.get();
  vec3 first;
  in.read(reinterpret_cast<char*>(&first), sizeof(first));
  EXPECT_EQ(magic, "PF");
  EXPECT_EQ(scale, "-1.0");  // little endian
  EXPECT_EQ(first, img.at(0, 4));
}

TEST(Image, ExrRoundTripIsExact) {
  Image img = gradient();
  write_image(temp("octrace-test.exr"), img);
  EXPECT_EQ(read_exr(temp("octrace-test.exr")).pixels, img.pixels);
}

TEST(Image, PngIsToneMappedSrgb) {
  Image img(2, 1);
  img.at(0, 0) = vec3(0.5f);
  img.at(1, 0) = vec3(4.0f, 0.0f, 0.3185f);
  write_image(temp("octrace-test.png"), img, ToneMap::Clamp, 0.0f);
  int w = 0, h = 0, n = 0;
  unsigned char* data = stbi_load(temp("octrace-test.png").c_str(), &w, &h, &n, 3);
  ASSERT_NE(data, nullptr);
  EXPECT_EQ(w, 2);
  EXPECT_EQ(data[0], 188);  // sRGB(0.5)
  EXPECT_EQ(data[3], 255);
  EXPECT_EQ(data[4], 0);
  EXPECT_EQ(data[5], 153);  // sRGB(0.3185) = 0.6
  stbi_image_free(data);
}

TEST(Image, PngStoresTheTopRowFirst) {
  Image img(1, 3);
  img.at(0, 0) = vec3(1.0f);  // the top row
  write_image(temp("octrace-rows.png"), img, ToneMap::Clamp, 0.0f);
  int w = 0, h = 0, n = 0;
  unsigned char* data = stbi_load(temp("octrace-rows.png").c_str(), &w, &h, &n, 3);
  ASSERT_NE(data, nullptr);
  EXPECT_EQ(h, 3);
  EXPECT_EQ(data[0], 255);
  EXPECT_EQ(data[3], 0);
  EXPECT_EQ(data[6], 0);
  stbi_image_free(data);
  std::filesystem::remove(temp("octrace-rows.png"));
}

TEST(Image, WritesAreAtomicAndCheckTheirTarget) {
  auto target = temp("octrace-atomic.pfm");
  write_image(target, gradient());
  auto before = std::filesystem::file_size(target);
  EXPECT_THROW(write_image(temp("octrace-test.bmp"), gradient()), Error);
  EXPECT_THROW(write_image("/nonexistent-folder/x.png", gradient()), Error);
  EXPECT_EQ(std::filesystem::file_size(target), before);
  for (const auto& entry : std::filesystem::directory_iterator(std::filesystem::temp_directory_path())) {
    EXPECT_EQ(entry.path().filename().string().find("octrace-atomic.pfm.tmp"), std::string::npos);
  }
}

TEST(Image, ExtensionIsLowerCasedWithItsDot) {
  EXPECT_EQ(image_extension("out/a.EXR"), ".exr");
  EXPECT_EQ(image_extension("b.Png"), ".png");
  EXPECT_EQ(image_extension("c.tar.PFM"), ".pfm");
  EXPECT_EQ(image_extension("no-extension"), "");
  EXPECT_TRUE(is_image_extension("d.EXR"));
  EXPECT_FALSE(is_image_extension("e.bmp"));
}

}  // namespace
}  // namespace ot
