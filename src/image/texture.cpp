// Texture decoding (stb_image: 8-bit RGBA, or float for Radiance HDR; OpenEXR through
// read_exr), mip chains by an exact box filter (each texel of level l + 1 averages the area
// of level l it covers, with fractional weights at the edges, so odd sizes are filtered
// correctly), and the packing into one texel buffer.
#include "image/texture.h"

#include <fmt/format.h>
#include <stb_image.h>

#include <algorithm>
#include <cmath>
#include <glm/glm.hpp>
#include <memory>
#include <type_traits>

#include "core/error.h"
#include "image/image.h"

namespace ot {
namespace {

using Linear = std::vector<float>;  // 4 floats per texel

// stb's RGBA texels (8-bit, or float for a Radiance HDR file) as a TextureImage.
template <class T>
TextureImage from_stb(T* data, int w, int h, const std::string& name, bool srgb) {
  if (!data) throw Error(name, std::string("cannot read texture: ") + stbi_failure_reason());
  std::unique_ptr<T, void (*)(void*)> owned(data, stbi_image_free);
  TextureImage image;
  image.name = name;
  image.width = w;
  image.height = h;
  const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 4;
  if constexpr (std::is_same_v<T, float>) {
    image.rgba_float.assign(data, data + n);
  } else {
    image.srgb = srgb;
    image.rgba.assign(data, data + n);
  }
  return image;
}

TextureImage from_exr(const std::filesystem::path& file) {
  const Image rgb = read_exr(file, "", "RGB", kMaxTextureSize);
  TextureImage image;
  image.name = file.string();
  image.width = rgb.width;
  image.height = rgb.height;
  image.rgba_float.reserve(rgb.pixels.size() * 4);
  for (const vec3& p : rgb.pixels) image.rgba_float.insert(image.rgba_float.end(), {p.x, p.y, p.z, 1.0f});
  return image;
}

Linear to_linear(const TextureImage& image) {
  if (image.is_float()) return image.rgba_float;
  Linear out(image.rgba.size());
  for (std::size_t i = 0; i < out.size(); ++i) {
    float v = float(image.rgba[i]) / 255.0f;
    out[i] = image.srgb && i % 4 != 3 ? srgb_decode(v) : v;
  }
  return out;
}

std::vector<std::uint8_t> to_bytes(const Linear& texels, bool srgb) {
  std::vector<std::uint8_t> out(texels.size());
  for (std::size_t i = 0; i < out.size(); ++i) {
    float v = std::clamp(texels[i], 0.0f, 1.0f);
    if (srgb && i % 4 != 3) v = srgb_encode(v);
    out[i] = static_cast<std::uint8_t>(std::lround(v * 255.0f));
  }
  return out;
}

// Weights of the source texels that destination texel d of n_dst covers (n_src >= n_dst).
struct Footprint {
  int first;
  std::vector<float> weights;
};

Footprint footprint(int d, int n_src, int n_dst) {
  double lo = double(d) * n_src / n_dst, hi = double(d + 1) * n_src / n_dst;
  Footprint f{static_cast<int>(std::floor(lo)), {}};
  for (int s = f.first; s < n_src && s < hi; ++s) {
    double overlap = std::min(hi, double(s + 1)) - std::max(lo, double(s));
    f.weights.push_back(static_cast<float>(overlap / (hi - lo)));
  }
  return f;
}

Linear downsample(const Linear& src, int w, int h, int w2, int h2) {
  Linear dst(static_cast<std::size_t>(w2) * static_cast<std::size_t>(h2) * 4, 0.0f);
  for (int y = 0; y < h2; ++y) {
    Footprint fy = footprint(y, h, h2);
    for (int x = 0; x < w2; ++x) {
      Footprint fx = footprint(x, w, w2);
      float* out = &dst[(static_cast<std::size_t>(y) * w2 + x) * 4];
      for (std::size_t j = 0; j < fy.weights.size(); ++j) {
        for (std::size_t i = 0; i < fx.weights.size(); ++i) {
          const float* in = &src[(static_cast<std::size_t>(fy.first + int(j)) * w + fx.first + int(i)) * 4];
          float wgt = fy.weights[j] * fx.weights[i];
          for (int c = 0; c < 4; ++c) out[c] += wgt * in[c];
        }
      }
    }
  }
  return dst;
}

int level_count(int w, int h) {
  int levels = 1;
  while ((w >> (levels - 1)) > 1 || (h >> (levels - 1)) > 1) ++levels;
  return levels;
}

void check_image(const TextureImage& image) {
  if (image.width <= 0 || image.height <= 0) throw Error(image.name, "texture is empty");
  if (image.width > kMaxTextureSize || image.height > kMaxTextureSize) {
    throw Error(image.name, fmt::format("texture is {}x{}, larger than {} texels on a side", image.width, image.height,
                                        kMaxTextureSize));
  }
  const std::size_t n = static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) * 4;
  if ((image.is_float() ? image.rgba_float.size() : image.rgba.size()) != n ||
      (image.is_float() && !image.rgba.empty()))
    throw Error(image.name, "texture data does not match its size");
}

// Every level's linear texels, level 0 first.
std::vector<Linear> linear_levels(const TextureImage& image) {
  check_image(image);
  std::vector<Linear> levels{to_linear(image)};
  int w = image.width, h = image.height;
  for (int l = 1; l < level_count(image.width, image.height); ++l) {
    int w2 = std::max(1, image.width >> l), h2 = std::max(1, image.height >> l);
    levels.push_back(downsample(levels.back(), w, h, w2, h2));
    w = w2;
    h = h2;
  }
  return levels;
}

// A linear value as a half, within half's finite range and not negative.
float half_range(float v) { return v > 0.0f ? std::min(v, 65504.0f) : 0.0f; }  // NaN > 0 is false

}  // namespace

float srgb_decode(float c) { return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f); }

float srgb_encode(float l) { return l <= 0.0031308f ? 12.92f * l : 1.055f * std::pow(l, 1.0f / 2.4f) - 0.055f; }

TextureImage read_texture(const std::filesystem::path& file, bool srgb) {
  if (image_extension(file) == ".exr") return from_exr(file);
  int w = 0, h = 0, n = 0;
  if (stbi_is_hdr(file.c_str())) {
    float* data = stbi_loadf(file.c_str(), &w, &h, &n, 4);  // before w and h are read
    return from_stb(data, w, h, file.string(), srgb);
  }
  unsigned char* data = stbi_load(file.c_str(), &w, &h, &n, 4);
  return from_stb(data, w, h, file.string(), srgb);
}

TextureImage decode_texture(std::span<const std::uint8_t> bytes, const std::string& name, bool srgb) {
  int w = 0, h = 0, n = 0;
  const int size = static_cast<int>(bytes.size());
  if (stbi_is_hdr_from_memory(bytes.data(), size)) {
    float* data = stbi_loadf_from_memory(bytes.data(), size, &w, &h, &n, 4);
    return from_stb(data, w, h, name, srgb);
  }
  unsigned char* data = stbi_load_from_memory(bytes.data(), size, &w, &h, &n, 4);
  return from_stb(data, w, h, name, srgb);
}

std::vector<std::vector<std::uint8_t>> build_mip_chain(const TextureImage& image) {
  if (image.is_float()) throw Error(image.name, "a float texture has no 8-bit mip chain");
  std::vector<Linear> linear = linear_levels(image);
  std::vector<std::vector<std::uint8_t>> levels{image.rgba};
  for (std::size_t l = 1; l < linear.size(); ++l) levels.push_back(to_bytes(linear[l], image.srgb));
  return levels;
}

std::vector<std::vector<float>> build_float_mip_chain(const TextureImage& image) {
  if (!image.is_float()) throw Error(image.name, "an 8-bit texture has no float mip chain");
  return linear_levels(image);
}

TexturePack pack_textures(const std::vector<TextureImage>& images, std::size_t max_bytes) {
  TexturePack pack;
  for (const TextureImage& image : images) {
    check_image(image);
    std::size_t words = 0;
    for (int l = 0; l < level_count(image.width, image.height); ++l) {
      words += static_cast<std::size_t>(std::max(1, image.width >> l)) *
               static_cast<std::size_t>(std::max(1, image.height >> l)) * (image.is_float() ? 2 : 1);
    }
    std::size_t bytes = pack.bytes() + words * 4 + sizeof(gpu::TextureDesc);
    if (bytes > max_bytes || pack.texels.size() + words > 0xffffffffu) {
      throw Error(image.name, fmt::format("textures need {} MiB with this one, more than the limit of {} MiB",
                                          (bytes + (1u << 20) - 1) >> 20, max_bytes >> 20));
    }
    gpu::TextureDesc d{};
    d.offset = static_cast<std::uint32_t>(pack.texels.size());
    d.width = static_cast<std::uint32_t>(image.width);
    d.height = static_cast<std::uint32_t>(image.height);
    d.levels = static_cast<std::uint32_t>(level_count(image.width, image.height));
    d.wrap_s = image.wrap_s;
    d.wrap_t = image.wrap_t;
    if (image.is_float()) {
      d.flags = OT_TEXTURE_HALF;
      for (const std::vector<float>& level : build_float_mip_chain(image)) {
        for (std::size_t i = 0; i < level.size(); i += 2)
          pack.texels.push_back(glm::packHalf2x16(glm::vec2(half_range(level[i]), half_range(level[i + 1]))));
      }
    } else {
      d.flags = image.srgb ? OT_TEXTURE_SRGB : 0u;
      for (const std::vector<std::uint8_t>& level : build_mip_chain(image)) {
        for (std::size_t i = 0; i < level.size(); i += 4) {
          pack.texels.push_back(std::uint32_t{level[i]} | std::uint32_t{level[i + 1]} << 8 |
                                std::uint32_t{level[i + 2]} << 16 | std::uint32_t{level[i + 3]} << 24);
        }
      }
    }
    pack.textures.push_back(d);
  }
  return pack;
}

}  // namespace ot
