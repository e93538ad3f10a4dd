// Textures for the GPU within GL 4.3: decoded images packed into one flat buffer with a
// box-filtered mip chain per texture, described by layout.h's TextureDesc (offset, size,
// level count, wrap modes, flags) as texture.glsl reads them. 8-bit images (PNG, JPEG and
// the other formats stb reads, from files or from memory, as .glb files embed them) are
// packed as RGBA8; sRGB ones (base colour, emission) are decoded to linear before
// filtering and encoded again per level, linear ones (metallic-roughness: G roughness, B
// metallic; normal maps) are filtered as stored. Float images (OpenEXR through
// image.h's read_exr, Radiance HDR through stb) are linear whatever the slot, and packed
// as RGBA16F.
#pragma once
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "shaders/layout.h"

namespace ot {

struct TextureImage {
  std::string name;  // what errors name: the file, or the model and image index
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgba;  // 8-bit: 4 bytes per texel, row-major, top row first
  bool srgb = false;               // rgba's colour is sRGB-encoded (never set for float texels)
  std::uint32_t wrap_s = OT_WRAP_REPEAT;
  std::uint32_t wrap_t = OT_WRAP_REPEAT;
  std::vector<float> rgba_float;  // or, with rgba empty, linear floats: 4 per texel, in the same order

  bool is_float() const { return !rgba_float.empty(); }
};

// By content: stb's formats, 8-bit or Radiance HDR (float); by the extension .exr:
// OpenEXR through read_exr (its RGB channels, alpha 1). `srgb` applies to 8-bit images
// only. Throws ot::Error naming the file (or `name`) if it cannot be decoded, and for an
// EXR file larger than kMaxTextureSize on a side, before its pixels are read.
TextureImage read_texture(const std::filesystem::path& file, bool srgb);
TextureImage decode_texture(std::span<const std::uint8_t> bytes, const std::string& name, bool srgb);

// An 8-bit image's mip levels as RGBA8, each made from the previous level's linear values.
std::vector<std::vector<std::uint8_t>> build_mip_chain(const TextureImage& image);
// A float image's mip levels, 4 floats per texel, by the same box filter.
std::vector<std::vector<float>> build_float_mip_chain(const TextureImage& image);

struct TexturePack {
  std::vector<std::uint32_t> texels;       // texels[] of texture_buffers.glsl: RGBA8 or RGBA16F words
  std::vector<gpu::TextureDesc> textures;  // textures[]

  std::size_t bytes() const { return texels.size() * 4 + textures.size() * sizeof(gpu::TextureDesc); }
};

inline constexpr int kMaxTextureSize = 16384;  // texels per side
inline constexpr std::size_t kDefaultTextureBytes = std::size_t{1} << 30;

// Float texels are clamped to half's finite range [0, 65504] (NaN: 0). Throws ot::Error
// naming the first texture that is empty, larger than kMaxTextureSize on a side, or takes
// the pack beyond max_bytes (the driver's storage-buffer limit, say).
TexturePack pack_textures(const std::vector<TextureImage>& images, std::size_t max_bytes = kDefaultTextureBytes);

// The exact sRGB transfer functions, on [0, 1].
float srgb_decode(float encoded);
float srgb_encode(float linear);

}  // namespace ot
