// Images: linear RGB float pixels, tone mapping to 8-bit sRGB, and the writers (.png,
// .exr, .pfm by extension) and readers (.pfm, .exr) octrace uses. Every write is atomic.
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "core/math.h"
#include "core/names.h"

namespace ot {

struct Image {
  int width = 0;
  int height = 0;
  std::vector<vec3> pixels;  // row-major, top row first

  Image() = default;
  Image(int w, int h) : width(w), height(h), pixels(static_cast<std::size_t>(w) * h, vec3(0.0f)) {}
  vec3& at(int x, int y) { return pixels[static_cast<std::size_t>(y) * width + x]; }
  const vec3& at(int x, int y) const { return pixels[static_cast<std::size_t>(y) * width + x]; }
};

enum class ToneMap { Clamp, Aces, Reinhard };
inline constexpr NameTable<ToneMap, 3> kToneMapNames{{"clamp", "aces", "reinhard"}};
ToneMap parse_tonemap(std::string_view name);  // throws ot::Error
std::string_view tonemap_name(ToneMap t);

// Exposure (EV stops), then the curve; the result is in [0, 1], still linear.
vec3 tonemap(vec3 linear, ToneMap curve, float exposure_ev);
float linear_to_srgb(float v);
// 8-bit sRGB, three bytes per pixel, top row first.
std::vector<std::uint8_t> to_srgb8(const Image& image, ToneMap curve, float exposure_ev);

// A named extra layer of an EXR file: channel "NAME.C" for each letter C of `channels`
// ("RGB", "XYZ", "Z"), taken from the pixels' x, y and z in that order.
struct ImageLayer {
  std::string name;
  std::string channels;
  const Image* image = nullptr;
};

// Writes by extension: .png (tone mapped sRGB), .exr (32-bit float, with any extra
// layers), .pfm (float, little endian, bottom row first). Throws ot::Error for an unknown
// extension, layers for another format than EXR, or I/O failure.
void write_image(const std::filesystem::path& file, const Image& image, ToneMap curve = ToneMap::Clamp,
                 float exposure_ev = 0.0f, const std::vector<ImageLayer>& layers = {});
// Whether write_image knows the extension of `file`.
bool is_image_extension(const std::filesystem::path& file);
// The extension of `file` with its dot, lower-cased (".exr" for "a.EXR"; "" without one).
std::string image_extension(const std::filesystem::path& file);

Image read_pfm(const std::filesystem::path& file);
// The RGB channels, or those of a layer ("albedo" with "RGB": albedo.R, albedo.G, albedo.B
// into x, y, z; a missing channel reads as 0). An image larger than max_side on a side is
// an error before its pixels are read.
Image read_exr(const std::filesystem::path& file, const std::string& layer = "", std::string_view channels = "RGB",
               int max_side = 65536);
Image read_image(const std::filesystem::path& file);  // .pfm, .exr, .hdr, .png

}  // namespace ot
