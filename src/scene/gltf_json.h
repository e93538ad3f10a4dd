// What the mesh importer (assimp 5.2) does not take from a glTF 2.0 file's JSON, read here
// from the JSON itself. In a rewritten copy of the file that the importer reads instead:
// KHR_materials_emissive_strength, which the importer ignores, is folded into the
// material's emissiveFactor; and KHR_texture_transform's texCoord, which the importer
// drops, becomes its textureInfo's texCoord (which it overrides). And the component count
// of COLOR_0 accessors, since the importer gives RGB colours an alpha of 0 rather than
// glTF's 1.
#pragma once
#include <cstddef>
#include <string>

namespace ot {

struct GltfJsonFacts {
  bool parsed = false;          // false: not JSON (or not a GLB container); the importer says why
  std::string rewritten;        // empty: the file as it is; else the file to import instead
  std::size_t rgb_colors = 0;   // COLOR_0 attributes of primitives with a VEC3 accessor
  std::size_t rgba_colors = 0;  // ... with a VEC4 accessor
};

// `bytes`: a whole .gltf (JSON) or .glb (binary container) file.
GltfJsonFacts inspect_gltf_json(const std::string& bytes, bool glb);

}  // namespace ot
