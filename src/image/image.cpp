#include "image/image.h"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <fmt/format.h>
#include <stb_image.h>
#include <stb_image_write.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <memory>

#include "core/atomic_file.h"
#include "core/error.h"

namespace ot {
namespace {

void write_pfm(const std::filesystem::path& tmp, const Image& image) {
  std::ofstream out(tmp, std::ios::binary);
  out << "PF\n" << image.width << " " << image.height << "\n-1.0\n";
  for (int y = image.height - 1; y >= 0; --y) {
    out.write(reinterpret_cast<const char*>(&image.at(0, y)), static_cast<std::streamsize>(sizeof(vec3)) * image.width);
  }
  if (!out) throw Error(tmp.string(), "write failed");
}

std::string channel_name(const std::string& layer, char c) {
  return layer.empty() ? std::string(1, c) : layer + "." + c;
}

// Slices for `channels` of an image's pixels (channel k: component k), whose first pixel
// lies `origin` pixels before base (an EXR data window's offset).
void insert_slices(Imf::FrameBuffer& fb, const std::string& layer, std::string_view channels, const Image& image,
                   std::ptrdiff_t origin = 0) {
  char* base = const_cast<char*>(reinterpret_cast<const char*>(image.pixels.data())) -
               origin * static_cast<std::ptrdiff_t>(sizeof(vec3));
  const std::size_t xs = sizeof(vec3), ys = sizeof(vec3) * static_cast<std::size_t>(image.width);
  for (std::size_t k = 0; k < channels.size() && k < 3; ++k) {
    fb.insert(channel_name(layer, channels[k]), Imf::Slice(Imf::FLOAT, base + k * sizeof(float), xs, ys, 1, 1, 0.0));
  }
}

void write_exr(const std::filesystem::path& tmp, const Image& image, const std::vector<ImageLayer>& layers) {
  Imf::Header header(image.width, image.height);
  header.compression() = Imf::ZIP_COMPRESSION;
  Imf::FrameBuffer fb;
  insert_slices(fb, "", "RGB", image);
  for (const ImageLayer& l : layers) insert_slices(fb, l.name, l.channels, *l.image);
  for (auto it = fb.begin(); it != fb.end(); ++it) header.channels().insert(it.name(), Imf::Channel(Imf::FLOAT));
  Imf::OutputFile file(tmp.c_str(), header);
  file.setFrameBuffer(fb);
  file.writePixels(image.height);
}

void write_png(const std::filesystem::path& tmp, const Image& image, const std::vector<std::uint8_t>& rgb) {
  if (!stbi_write_png(tmp.c_str(), image.width, image.height, 3, rgb.data(), image.width * 3)) {
    throw Error(tmp.string(), "PNG write failed");
  }
}

}  // namespace

ToneMap parse_tonemap(std::string_view name) {
  if (auto t = kToneMapNames.find(name)) return *t;
  throw Error("--tonemap", fmt::format("unknown tone mapping \"{}\" (expected {})", name, kToneMapNames.list()));
}

std::string_view tonemap_name(ToneMap t) { return kToneMapNames.name(t); }

vec3 tonemap(vec3 c, ToneMap curve, float exposure_ev) {
  c *= std::exp2(exposure_ev);
  if (curve == ToneMap::Reinhard) c = c / (vec3(1.0f) + c);
  if (curve == ToneMap::Aces) {
    // Narkowicz's fit of the ACES filmic curve.
    c = (c * (2.51f * c + vec3(0.03f))) / (c * (2.43f * c + vec3(0.59f)) + vec3(0.14f));
  }
  return glm::clamp(c, vec3(0.0f), vec3(1.0f));
}

float linear_to_srgb(float v) { return v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f; }

std::vector<std::uint8_t> to_srgb8(const Image& image, ToneMap curve, float exposure_ev) {
  std::vector<std::uint8_t> out(image.pixels.size() * 3);
  for (std::size_t i = 0; i < image.pixels.size(); ++i) {
    vec3 c = tonemap(image.pixels[i], curve, exposure_ev);
    for (int k = 0; k < 3; ++k) {
      out[3 * i + k] =
          static_cast<std::uint8_t>(std::lround(255.0f * linear_to_srgb(std::isfinite(c[k]) ? c[k] : 0.0f)));
    }
  }
  return out;
}

std::string image_extension(const std::filesystem::path& file) {
  std::string e = file.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return e;
}

bool is_image_extension(const std::filesystem::path& file) {
  std::string e = image_extension(file);
  return e == ".png" || e == ".exr" || e == ".pfm";
}

void write_image(const std::filesystem::path& file, const Image& image, ToneMap curve, float exposure_ev,
                 const std::vector<ImageLayer>& layers) {
  std::string e = image_extension(file);
  if (!is_image_extension(file)) {
    throw Error(file.string(), "unknown image format \"" + e + "\" (expected .png, .exr or .pfm)");
  }
  if (!layers.empty() && e != ".exr") throw Error(file.string(), "only an EXR file holds extra layers");
  for (const ImageLayer& l : layers) {
    if (!l.image || l.image->width != image.width || l.image->height != image.height)
      throw Error(file.string(), fmt::format("layer {} is not the image's size", l.name));
  }
  if (!std::isfinite(exposure_ev)) throw Error(file.string(), "the exposure is not a finite number");
  // A picture with nothing in it is written, but never silently: say so, and how much.
  std::vector<std::uint8_t> rgb;
  bool black = true;
  if (e == ".png") {
    rgb = to_srgb8(image, curve, exposure_ev);
    black = std::all_of(rgb.begin(), rgb.end(), [](std::uint8_t v) { return v == 0; });
  } else {
    black = std::all_of(image.pixels.begin(), image.pixels.end(), [](vec3 c) { return c == vec3(0.0f); });
  }
  if (black && !image.pixels.empty()) {
    warn(fmt::format("{}: the image is entirely black (all {} pixels are 0)", file.string(), image.pixels.size()));
  }
  write_atomically(file, [&](const std::filesystem::path& tmp) {
    try {
      if (e == ".png") write_png(tmp, image, rgb);
      if (e == ".exr") write_exr(tmp, image, layers);
      if (e == ".pfm") write_pfm(tmp, image);
    } catch (const Error&) {
      throw Error(file.string(), "cannot write image");
    } catch (const std::exception& ex) {
      throw Error(file.string(), std::string("cannot write image: ") + ex.what());
    }
  });
}

Image read_pfm(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw Error(file.string(), "cannot open");
  std::string magic;
  int w = 0, h = 0;
  float scale = 0.0f;
  in >> magic >> w >> h >> scale;
  in.get();
  if (magic != "PF" || w <= 0 || h <= 0 || w > 65536 || h > 65536 || scale == 0.0f) {
    throw Error(file.string(), "not a colour PFM file");
  }
  if (scale > 0.0f) throw Error(file.string(), "big-endian PFM is not supported");
  Image image(w, h);
  for (int y = h - 1; y >= 0; --y) {
    in.read(reinterpret_cast<char*>(&image.at(0, y)), static_cast<std::streamsize>(sizeof(vec3)) * w);
  }
  if (!in) throw Error(file.string(), "PFM file is truncated");
  return image;
}

Image read_exr(const std::filesystem::path& file, const std::string& layer, std::string_view channels, int max_side) {
  std::unique_ptr<Imf::InputFile> in;
  try {
    in = std::make_unique<Imf::InputFile>(file.c_str());
  } catch (const std::exception& ex) {
    throw Error(file.string(), std::string("cannot read EXR: ") + ex.what());
  }
  const Imath::Box2i dw = in->header().dataWindow();
  const std::int64_t w = std::int64_t{dw.max.x} - dw.min.x + 1, h = std::int64_t{dw.max.y} - dw.min.y + 1;
  if (w <= 0 || h <= 0) throw Error(file.string(), fmt::format("EXR data window is {}x{}", w, h));
  if (w > max_side || h > max_side)
    throw Error(file.string(), fmt::format("image is {}x{}, larger than {} pixels on a side", w, h, max_side));
  try {
    Image image(static_cast<int>(w), static_cast<int>(h));
    Imf::FrameBuffer fb;
    insert_slices(fb, layer, channels, image,
                  static_cast<std::ptrdiff_t>(dw.min.x) + static_cast<std::ptrdiff_t>(dw.min.y) * w);
    in->setFrameBuffer(fb);
    in->readPixels(dw.min.y, dw.max.y);
    return image;
  } catch (const std::exception& ex) {
    throw Error(file.string(), std::string("cannot read EXR: ") + ex.what());
  }
}

Image read_image(const std::filesystem::path& file) {
  std::string e = image_extension(file);
  if (e == ".pfm") return read_pfm(file);
  if (e == ".exr") return read_exr(file);
  int w = 0, h = 0, n = 0;
  // stb converts 8-bit files to linear with its default gamma of 2.2.
  float* data = stbi_loadf(file.c_str(), &w, &h, &n, 3);
  if (!data) throw Error(file.string(), std::string("cannot read image: ") + stbi_failure_reason());
  Image image(w, h);
  std::memcpy(image.pixels.data(), data, image.pixels.size() * sizeof(vec3));
  stbi_image_free(data);
  return image;
}

}  // namespace ot
