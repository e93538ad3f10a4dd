// inspect_gltf_json: the JSON of a .gltf file, or the first (JSON) chunk of a .glb file,
// parsed with nlohmann::json; a rewrite keeps every other chunk of a .glb byte for byte.
#include "scene/gltf_json.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdint>
#include <cstring>

namespace ot {
namespace {

using nlohmann::json;

constexpr std::uint32_t kGlbMagic = 0x46546C67;   // "glTF"
constexpr std::uint32_t kJsonChunk = 0x4E4F534A;  // "JSON"
constexpr std::size_t kGlbHeader = 12;
constexpr std::size_t kChunkHeader = 8;

std::uint32_t read_u32(const std::string& bytes, std::size_t at) {
  std::uint32_t v = 0;
  std::memcpy(&v, bytes.data() + at, sizeof(v));
  return v;
}

void append_u32(std::string& out, std::uint32_t v) { out.append(reinterpret_cast<const char*>(&v), sizeof(v)); }

// The JSON chunk of a GLB file as [offset, offset + length), or false.
bool glb_json_chunk(const std::string& bytes, std::size_t& offset, std::size_t& length) {
  if (bytes.size() < kGlbHeader + kChunkHeader || read_u32(bytes, 0) != kGlbMagic) return false;
  length = read_u32(bytes, kGlbHeader);
  offset = kGlbHeader + kChunkHeader;
  return read_u32(bytes, kGlbHeader + 4) == kJsonChunk && length <= bytes.size() - offset;
}

// Multiplies emissiveFactor by KHR_materials_emissive_strength's emissiveStrength and drops
// the extension (so that an importer that knows it does not apply it twice).
bool fold_emissive_strength(json& doc) {
  bool changed = false;
  auto materials = doc.find("materials");
  if (materials == doc.end() || !materials->is_array()) return false;
  for (json& m : *materials) {
    if (!m.is_object() || !m.contains("extensions") || !m["extensions"].is_object()) continue;
    json& ext = m["extensions"];
    auto strength = ext.find("KHR_materials_emissive_strength");
    if (strength == ext.end()) continue;
    double s = 1.0;
    if (strength->is_object() && strength->contains("emissiveStrength") && (*strength)["emissiveStrength"].is_number())
      s = (*strength)["emissiveStrength"].get<double>();
    if (!std::isfinite(s) || s < 0.0) s = 1.0;
    json factor = m.value("emissiveFactor", json::array({0.0, 0.0, 0.0}));
    if (factor.is_array()) {
      for (json& c : factor) {
        if (c.is_number()) c = c.get<double>() * s;
      }
      m["emissiveFactor"] = factor;
    }
    ext.erase(strength);
    changed = true;
  }
  return changed;
}

// KHR_texture_transform's texCoord overrides its textureInfo's texCoord; the importer reads
// only the textureInfo's. Every object under a material (the textureInfos of the core
// material and of its extensions) that has the extension with a texCoord gets that
// texCoord as its own. textureInfos lie at most 4 levels below the materials array (a
// material, its extensions, one extension, its texture): deeper values are not visited.
bool fold_texcoord_override(json& j, int depth) {
  bool changed = false;
  if ((!j.is_array() && !j.is_object()) || depth > 6) return false;
  for (json& e : j) changed = fold_texcoord_override(e, depth + 1) || changed;  // an object's values
  if (j.is_array()) return changed;
  auto ext = j.find("extensions");
  if (ext == j.end() || !ext->is_object()) return changed;
  auto transform = ext->find("KHR_texture_transform");
  if (transform == ext->end() || !transform->is_object()) return changed;
  auto texcoord = transform->find("texCoord");
  if (texcoord == transform->end() || !texcoord->is_number_unsigned()) return changed;
  if (j.value("texCoord", json()) == *texcoord) return changed;
  j["texCoord"] = *texcoord;
  return true;
}

bool fold_texcoord_overrides(json& doc) {
  auto materials = doc.find("materials");
  return materials != doc.end() && materials->is_array() && fold_texcoord_override(*materials, 0);
}

void count_colors(const json& doc, GltfJsonFacts& facts) {
  auto meshes = doc.find("meshes");
  auto accessors = doc.find("accessors");
  if (meshes == doc.end() || !meshes->is_array() || accessors == doc.end() || !accessors->is_array()) return;
  for (const json& mesh : *meshes) {
    if (!mesh.is_object() || !mesh.contains("primitives") || !mesh["primitives"].is_array()) continue;
    for (const json& p : mesh["primitives"]) {
      if (!p.is_object() || !p.contains("attributes") || !p["attributes"].is_object()) continue;
      const json& attributes = p["attributes"];
      auto color = attributes.find("COLOR_0");
      if (color == attributes.end() || !color->is_number_unsigned()) continue;
      const auto index = color->get<std::uint64_t>();
      if (index >= accessors->size() || !(*accessors)[index].is_object()) continue;
      const std::string type = (*accessors)[index].value("type", "");
      facts.rgb_colors += type == "VEC3" ? 1 : 0;
      facts.rgba_colors += type == "VEC4" ? 1 : 0;
    }
  }
}

std::string glb_with_json(const std::string& bytes, std::size_t offset, std::size_t length, std::string text) {
  while (text.size() % 4 != 0) text += ' ';
  const std::size_t rest = offset + length;
  std::string out = bytes.substr(0, 8);
  append_u32(out, static_cast<std::uint32_t>(kGlbHeader + kChunkHeader + text.size() + (bytes.size() - rest)));
  append_u32(out, static_cast<std::uint32_t>(text.size()));
  append_u32(out, kJsonChunk);
  out += text;
  out.append(bytes, rest, std::string::npos);
  return out;
}

}  // namespace

GltfJsonFacts inspect_gltf_json(const std::string& bytes, bool glb) {
  GltfJsonFacts facts;
  std::size_t offset = 0, length = bytes.size();
  if (glb && !glb_json_chunk(bytes, offset, length)) return facts;
  json doc = json::parse(bytes.begin() + static_cast<std::ptrdiff_t>(offset),
                         bytes.begin() + static_cast<std::ptrdiff_t>(offset + length), nullptr, false);
  if (doc.is_discarded() || !doc.is_object()) return facts;
  facts.parsed = true;
  count_colors(doc, facts);
  const bool strength = fold_emissive_strength(doc);
  if (!fold_texcoord_overrides(doc) && !strength) return facts;
  std::string text = doc.dump();
  if (!glb) {
    facts.rewritten = std::move(text);
  } else if (text.size() + bytes.size() < std::size_t(0xFFFFFFF0u)) {
    facts.rewritten = glb_with_json(bytes, offset, length, std::move(text));
  }
  return facts;
}

}  // namespace ot
