// Textures for the GPU within GL 4.3: decoded 8-bit RGBA images (PNG, JPEG and the other
// formats stb reads, from files or from memory, as .glb files embed them) packed into one
// flat buffer of RGBA8 texels with a box-filtered mip chain per texture, described by
// layout.h's TextureDesc (offset, size, level count, wrap modes, sRGB flag) as
// texture.glsl reads them. sRGB images (base colour, emission) are decoded to linear
// before filtering and encoded again per level; linear ones (metallic-roughness: G
// roughness, B metallic; normal maps) are filtered as stored.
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
  std::vector<std::uint8_t> rgba;  // 4 bytes per texel, row-major, top row first
  bool srgb = false;
  std::uint32_t wrap_s = OT_WRAP_REPEAT;
  std::uint32_t wrap_t = OT_WRAP_REPEAT;
};

// Throws ot::Error naming the file (or `name`) if it cannot be decoded.
TextureImage read_texture(const std::filesystem::path& file, bool srgb);
TextureImage decode_texture(std::span<const std::uint8_t> bytes, const std::string& name, bool srgb);

// One mip level as RGBA8, the next one made from the previous level's linear values.
std::vector<std::vector<std::uint8_t>> build_mip_chain(const TextureImage& image);

struct TexturePack {
  std::vector<std::uint32_t> texels;       // texels[] of texture_buffers.glsl: RGBA8, r in the low byte
  std::vector<gpu::TextureDesc> textures;  // textures[]

  std::size_t bytes() const { return texels.size() * 4 + textures.size() * sizeof(gpu::TextureDesc); }
};

inline constexpr int kMaxTextureSize = 16384;  // texels per side
inline constexpr std::size_t kDefaultTextureBytes = std::size_t{1} << 30;

// Throws ot::Error naming the first texture that is empty, larger than kMaxTextureSize on
// a side, or takes the pack beyond max_bytes (the driver's storage-buffer limit, say).
TexturePack pack_textures(const std::vector<TextureImage>& images, std::size_t max_bytes = kDefaultTextureBytes);

// The exact sRGB transfer functions, on [0, 1].
float srgb_decode(float encoded);
float srgb_encode(float linear);

}  // namespace ot
