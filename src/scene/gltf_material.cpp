// glTF materials from assimp 5.2's keys (material.h, GltfMaterial.h): the metallic-roughness
// factors, KHR_materials_ior / transmission / clearcoat, alpha mode and cutoff, double
// sidedness, and the textures: base colour (sRGB), metallic-roughness (linear, stored by
// the importer as aiTextureType_UNKNOWN 0), normal (linear), emission (sRGB), and the clear
// coat's (linear, aiTextureType_CLEARCOAT 0 its factor in R, 1 its roughness in G, 2 its normal). The importer stores
// KHR_texture_transform in its own convention, undone here (see gltf_transform).
#include "scene/gltf_material.h"

#include <assimp/GltfMaterial.h>
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <span>

#include "core/error.h"
#include "core/file.h"
#include "image/image.h"

namespace ot {
namespace {

// The size an image's header declares (PNG, JPEG: what glTF allows), or false.
bool png_size(std::span<const std::uint8_t> b, int& w, int& h) {
  static constexpr std::uint8_t kSignature[] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  if (b.size() < 24 || std::memcmp(b.data(), kSignature, 8) != 0 || std::memcmp(b.data() + 12, "IHDR", 4) != 0)
    return false;
  auto be32 = [&](std::size_t at) {
    return (std::uint32_t(b[at]) << 24) | (std::uint32_t(b[at + 1]) << 16) | (std::uint32_t(b[at + 2]) << 8) |
           b[at + 3];
  };
  w = static_cast<int>(std::min<std::uint32_t>(be32(16), 1u << 30));
  h = static_cast<int>(std::min<std::uint32_t>(be32(20), 1u << 30));
  return true;
}

bool jpeg_size(std::span<const std::uint8_t> b, int& w, int& h) {
  if (b.size() < 4 || b[0] != 0xFF || b[1] != 0xD8) return false;
  std::size_t at = 2;
  while (at + 4 <= b.size()) {
    if (b[at] != 0xFF) return false;
    const std::uint8_t marker = b[at + 1];
    if (marker == 0xFF || marker == 0x01 || (marker >= 0xD0 && marker <= 0xD7)) {
      at += marker == 0xFF ? 1 : 2;
      continue;
    }
    const std::size_t length = (std::size_t(b[at + 2]) << 8) | b[at + 3];
    const bool sof = marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC;
    if (sof && at + 9 <= b.size()) {
      h = (int(b[at + 5]) << 8) | b[at + 6];
      w = (int(b[at + 7]) << 8) | b[at + 8];
      return true;
    }
    at += 2 + length;
  }
  return false;
}

// Refuses an image whose header declares more than kMaxTextureSize texels on a side before
// it is decoded (a small file can declare a huge image).
void check_declared_size(std::span<const std::uint8_t> bytes, const std::string& model, const std::string& texture) {
  int w = 0, h = 0;
  if (!png_size(bytes, w, h) && !jpeg_size(bytes, w, h)) return;
  if (w > kMaxTextureSize || h > kMaxTextureSize) {
    throw Error(model,
                fmt::format("texture {} is {}x{}, larger than {} texels on a side", texture, w, h, kMaxTextureSize));
  }
}

void check_decoded_size(const TextureImage& image, const std::string& model, const std::string& texture) {
  if (image.width > kMaxTextureSize || image.height > kMaxTextureSize) {
    throw Error(model, fmt::format("texture {} is {}x{}, larger than {} texels on a side", texture, image.width,
                                   image.height, kMaxTextureSize));
  }
}

std::string percent_decoded(const std::string& uri) {
  auto hex = [](char c) { return std::isxdigit(static_cast<unsigned char>(c)) != 0; };
  std::string out;
  for (std::size_t i = 0; i < uri.size(); ++i) {
    if (uri[i] == '%' && i + 2 < uri.size() && hex(uri[i + 1]) && hex(uri[i + 2])) {
      out += static_cast<char>(std::stoi(uri.substr(i + 1, 2), nullptr, 16));
      i += 2;
    } else {
      out += uri[i];
    }
  }
  return out;
}

}  // namespace

std::int32_t GltfImages::index(const std::string& source, bool srgb, std::uint32_t wrap_s, std::uint32_t wrap_t) {
  const auto key = std::make_tuple(source, srgb, wrap_s, wrap_t);
  if (auto it = index_.find(key); it != index_.end()) return it->second;
  TextureImage image;
  if (auto it = decoded_.find(source); it != decoded_.end()) {
    image = images_[static_cast<std::size_t>(it->second)];
  } else {
    image = load(source);
    decoded_[source] = static_cast<std::int32_t>(images_.size());
  }
  image.srgb = srgb && !image.is_float();
  image.wrap_s = wrap_s;
  image.wrap_t = wrap_t;
  const auto i = static_cast<std::int32_t>(images_.size());
  images_.push_back(std::move(image));
  index_[key] = i;
  return i;
}

TextureImage GltfImages::load(const std::string& source) const {
  if (!source.empty() && source[0] == '*') return load_embedded(source);
  return load_external(source);
}

TextureImage GltfImages::load_embedded(const std::string& source) const {
  const std::string texture = "image " + source.substr(1);
  const aiTexture* t = scene_.GetEmbeddedTexture(source.c_str());
  if (!t || !t->pcData) throw Error(model_, fmt::format("texture {} is not in the file", texture));
  const std::string name = fmt::format("{}: {}", model_, texture);
  if (t->mHeight == 0) {  // compressed (PNG, JPEG): mWidth bytes
    std::span<const std::uint8_t> bytes(reinterpret_cast<const std::uint8_t*>(t->pcData), t->mWidth);
    check_declared_size(bytes, model_, texture);
    TextureImage image = decode_texture(bytes, name, false);
    check_decoded_size(image, model_, texture);
    return image;
  }
  if (t->mWidth > unsigned(kMaxTextureSize) || t->mHeight > unsigned(kMaxTextureSize)) {
    throw Error(model_, fmt::format("texture {} is {}x{}, larger than {} texels on a side", texture, t->mWidth,
                                    t->mHeight, kMaxTextureSize));
  }
  TextureImage image;  // raw aiTexels, BGRA
  image.name = name;
  image.width = static_cast<int>(t->mWidth);
  image.height = static_cast<int>(t->mHeight);
  image.rgba.reserve(std::size_t(t->mWidth) * t->mHeight * 4);
  for (std::size_t i = 0; i < std::size_t(t->mWidth) * t->mHeight; ++i) {
    const aiTexel& p = t->pcData[i];
    image.rgba.insert(image.rgba.end(), {p.r, p.g, p.b, p.a});
  }
  return image;
}

TextureImage GltfImages::load_external(const std::string& source) const {
  // A glTF URI is percent-encoded ("my%20texture.png"); the importer passes it on as written.
  const std::filesystem::path folder = std::filesystem::path(model_).parent_path();
  std::filesystem::path file = folder / percent_decoded(source);
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec) && std::filesystem::is_regular_file(folder / source, ec))
    file = folder / source;
  if (!std::filesystem::is_regular_file(file, ec))
    throw Error(model_, fmt::format("texture {} not found", file.string()));
  try {
    if (image_extension(file) == ".exr") return read_texture(file, false);  // read_exr checks the size first
    std::string bytes = read_whole_file(file, "cannot open texture");
    std::span<const std::uint8_t> view(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
    check_declared_size(view, model_, file.string());
    TextureImage image = decode_texture(view, file.string(), false);
    check_decoded_size(image, model_, file.string());
    return image;
  } catch (const Error& e) {
    if (std::string(e.what()).rfind(model_ + ":", 0) == 0) throw;
    throw Error(model_, fmt::format("texture {}", e.what()));
  }
}

namespace {

float factor(const aiMaterial& m, const char* key, unsigned type, unsigned index, float fallback, float lo, float hi) {
  float v = fallback;
  if (m.Get(key, type, index, v) != AI_SUCCESS || !std::isfinite(v)) return fallback;
  return std::clamp(v, lo, hi);
}

glm::vec4 color4(const aiMaterial& m, const char* key, unsigned type, unsigned index, glm::vec4 fallback) {
  aiColor4D c;
  if (m.Get(key, type, index, c) != AI_SUCCESS) return fallback;
  glm::vec4 v(c.r, c.g, c.b, c.a);
  for (int k = 0; k < 4; ++k) v[k] = std::isfinite(v[k]) ? v[k] : fallback[k];
  return v;
}

std::uint32_t wrap_mode(const aiMaterial& m, const char* key, aiTextureType type, unsigned index) {
  int mode = aiTextureMapMode_Wrap;
  if (m.Get(key, type, index, mode) != AI_SUCCESS) return OT_WRAP_REPEAT;
  if (mode == aiTextureMapMode_Clamp || mode == aiTextureMapMode_Decal) return OT_WRAP_CLAMP;
  if (mode == aiTextureMapMode_Mirror) return OT_WRAP_MIRROR;
  return OT_WRAP_REPEAT;
}

// KHR_texture_transform back from assimp 5.2's aiUVTransform: the importer negates the
// rotation and moves the offset so that its own convention (v flipped, rotation about the
// image centre) gives the same lookup:
//   t.x = sx/2 (1 - cos r + sin r) + offset.x,   t.y = sy/2 (sin r + cos r - 1) + 1 - sy - offset.y.
// TextureSlot holds glTF's values: uv' = offset + R(rotation) (scale * uv).
void gltf_transform(const aiUVTransform& t, TextureSlot& slot) {
  const float sx = t.mScaling.x, sy = t.mScaling.y, r = -t.mRotation;
  const float c = std::cos(r), s = std::sin(r);
  const glm::vec2 offset(t.mTranslation.x - 0.5f * sx * (1.0f - c + s),
                         0.5f * sy * (s + c - 1.0f) + 1.0f - sy - t.mTranslation.y);
  if (!std::isfinite(sx) || !std::isfinite(sy) || !std::isfinite(r) || !std::isfinite(offset.x) ||
      !std::isfinite(offset.y))
    return;
  slot.scale = {sx, sy};
  slot.rotation = r;
  slot.offset = offset;
}

struct SlotSpec {
  aiTextureType type;
  unsigned index;
  bool srgb;
  const char* what;  // for warnings
};

TextureSlot read_slot(const aiMaterial& m, const SlotSpec& spec, GltfImages& images, const std::string& material,
                      std::vector<std::string>& warnings) {
  TextureSlot slot;
  aiString path;
  if (m.Get(AI_MATKEY_TEXTURE(spec.type, spec.index), path) != AI_SUCCESS || path.length == 0) return slot;
  int uv = 0;
  if (m.Get(AI_MATKEY_UVWSRC(spec.type, spec.index), uv) == AI_SUCCESS && (uv == 0 || uv == 1)) {
    slot.texcoord = static_cast<std::uint32_t>(uv);
  } else if (uv != 0) {
    warnings.push_back(fmt::format("material {}: the {} texture uses TEXCOORD_{}; octrace reads TEXCOORD_0 instead",
                                   material, spec.what, uv));
  }
  aiUVTransform transform;
  if (m.Get(AI_MATKEY_UVTRANSFORM(spec.type, spec.index), transform) == AI_SUCCESS) gltf_transform(transform, slot);
  const std::uint32_t wrap_s = wrap_mode(m, AI_MATKEY_MAPPINGMODE_U(spec.type, spec.index));
  const std::uint32_t wrap_t = wrap_mode(m, AI_MATKEY_MAPPINGMODE_V(spec.type, spec.index));
  slot.image = images.index(path.C_Str(), spec.srgb, wrap_s, wrap_t);
  return slot;
}

std::uint32_t alpha_mode(const aiMaterial& m, const std::string& material, std::vector<std::string>& warnings) {
  aiString mode;
  if (m.Get(AI_MATKEY_GLTF_ALPHAMODE, mode) != AI_SUCCESS) return OT_ALPHA_OPAQUE;
  const std::string s = mode.C_Str();
  if (s == "MASK") return OT_ALPHA_MASK;
  if (s == "BLEND") return OT_ALPHA_BLEND;
  if (s != "OPAQUE")
    warnings.push_back(fmt::format("material {}: unknown alphaMode \"{}\" (OPAQUE used)", material, s));
  return OT_ALPHA_OPAQUE;
}

void read_factors(const aiMaterial& m, PbrDesc& d) {
  d.base_color = glm::clamp(color4(m, AI_MATKEY_BASE_COLOR, glm::vec4(1.0f)), glm::vec4(0.0f), glm::vec4(1.0f));
  d.metallic = factor(m, AI_MATKEY_METALLIC_FACTOR, 1.0f, 0.0f, 1.0f);
  d.roughness = factor(m, AI_MATKEY_ROUGHNESS_FACTOR, 1.0f, 0.0f, 1.0f);
  d.ior = factor(m, AI_MATKEY_REFRACTI, 1.5f, 1.0f, 100.0f);
  d.transmission = factor(m, AI_MATKEY_TRANSMISSION_FACTOR, 0.0f, 0.0f, 1.0f);
  d.clearcoat = factor(m, AI_MATKEY_CLEARCOAT_FACTOR, 0.0f, 0.0f, 1.0f);
  d.clearcoat_roughness = factor(m, AI_MATKEY_CLEARCOAT_ROUGHNESS_FACTOR, 0.0f, 0.0f, 1.0f);
  const float strength = factor(m, AI_MATKEY_EMISSIVE_INTENSITY, 1.0f, 0.0f, 1e30f);
  d.emission = glm::max(vec3(color4(m, AI_MATKEY_COLOR_EMISSIVE, glm::vec4(0.0f))), vec3(0.0f)) * strength;
  if (!finite(d.emission)) d.emission = vec3(0.0f);
  d.normal_scale = factor(m, AI_MATKEY_GLTF_TEXTURE_SCALE(aiTextureType_NORMALS, 0), 1.0f, -1e30f, 1e30f);
  d.alpha_cutoff = factor(m, AI_MATKEY_GLTF_ALPHACUTOFF, 0.5f, 0.0f, 1e30f);
  bool two_sided = false;
  d.double_sided = m.Get(AI_MATKEY_TWOSIDED, two_sided) == AI_SUCCESS && two_sided;
}

// The textures a glTF material may have that octrace does not use (occlusion aside, which
// a path tracer has no use for).
void warn_unused_textures(const aiMaterial& m, const std::string& material, std::vector<std::string>& warnings) {
  std::vector<std::string> unused;
  if (m.GetTextureCount(aiTextureType_TRANSMISSION) > 0) unused.push_back("transmission");
  if (m.GetTextureCount(aiTextureType_SHEEN) > 0) unused.push_back("sheen");
  if (unused.empty()) return;
  warnings.push_back(fmt::format("material {}: its {} texture(s) are not used (their factors are)", material,
                                 fmt::join(unused, ", ")));
}

}  // namespace

MeshMaterial convert_gltf_material(const aiMaterial& m, unsigned index, GltfImages& images,
                                   std::vector<std::string>& warnings) {
  MeshMaterial out;
  aiString name;
  const bool named = m.Get(AI_MATKEY_NAME, name) == AI_SUCCESS && name.length > 0;
  out.name = named ? name.C_Str() : fmt::format("material{}", index);
  out.pbr = true;
  PbrDesc& d = out.desc;
  read_factors(m, d);
  d.alpha_mode = alpha_mode(m, out.name, warnings);
  d.base_color_texture = read_slot(m, {aiTextureType_BASE_COLOR, 0, true, "base colour"}, images, out.name, warnings);
  d.metallic_roughness_texture =
      read_slot(m, {AI_MATKEY_GLTF_PBRMETALLICROUGHNESS_METALLICROUGHNESS_TEXTURE, false, "metallic-roughness"}, images,
                out.name, warnings);
  d.normal_texture = read_slot(m, {aiTextureType_NORMALS, 0, false, "normal"}, images, out.name, warnings);
  d.emission_texture = read_slot(m, {aiTextureType_EMISSIVE, 0, true, "emissive"}, images, out.name, warnings);
  d.clearcoat_normal_texture =
      read_slot(m, {AI_MATKEY_CLEARCOAT_NORMAL_TEXTURE, false, "clearcoat normal"}, images, out.name, warnings);
  d.clearcoat_texture = read_slot(m, {AI_MATKEY_CLEARCOAT_TEXTURE, false, "clearcoat"}, images, out.name, warnings);
  d.clearcoat_roughness_texture =
      read_slot(m, {AI_MATKEY_CLEARCOAT_ROUGHNESS_TEXTURE, false, "clearcoat roughness"}, images, out.name, warnings);
  warn_unused_textures(m, out.name, warnings);
  out.diffuse = vec3(d.base_color);
  out.emission = d.emission;
  return out;
}

bool any_normal_map(const aiScene& scene) {
  for (unsigned i = 0; i < scene.mNumMaterials; ++i) {
    const aiMaterial* m = scene.mMaterials ? scene.mMaterials[i] : nullptr;
    if (!m) continue;
    aiString path;
    if (m->Get(AI_MATKEY_TEXTURE(aiTextureType_NORMALS, 0), path) == AI_SUCCESS ||
        m->Get(AI_MATKEY_TEXTURE(aiTextureType_CLEARCOAT, 2), path) == AI_SUCCESS)
      return true;
  }
  return false;
}

}  // namespace ot
