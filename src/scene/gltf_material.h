// glTF 2.0 materials as assimp 5.2's glTF importer gives them, made into MeshMaterials
// with PbrDesc (scene/pbr_desc.h) filled, and the images their textures use decoded into
// Mesh::images (deduplicated by source, sRGB flag and wrap modes).
#pragma once
#include <assimp/material.h>
#include <assimp/scene.h>

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "scene/mesh.h"

namespace ot {

// The images of one file's textures: embedded ("*N", aiScene::mTextures) or files relative
// to the model's folder (read_texture's formats: an .exr file through read_exr). Throws
// ot::Error naming the model and the texture ("image N" or its file) when one is missing,
// cannot be decoded or is larger than kMaxTextureSize.
class GltfImages {
public:
  GltfImages(const aiScene& scene, const std::string& model, std::vector<TextureImage>& images)
      : scene_(scene), model_(model), images_(images) {}
  // The index into the images of `source` (assimp's texture path) with these flags.
  std::int32_t index(const std::string& source, bool srgb, std::uint32_t wrap_s, std::uint32_t wrap_t);

private:
  TextureImage load(const std::string& source) const;
  TextureImage load_embedded(const std::string& source) const;
  TextureImage load_external(const std::string& source) const;

  const aiScene& scene_;
  std::string model_;
  std::vector<TextureImage>& images_;
  std::map<std::tuple<std::string, bool, std::uint32_t, std::uint32_t>, std::int32_t> index_;
  std::map<std::string, std::int32_t> decoded_;  // source -> an image decoded from it
};

// `pbr` set and `desc` filled (factors, alpha, textures); diffuse and emission the base
// colour and emission. Problems that do not stop the load (a texture on TEXCOORD_2, the
// textures octrace does not use) are added to `warnings`.
MeshMaterial convert_gltf_material(const aiMaterial& m, unsigned index, GltfImages& images,
                                   std::vector<std::string>& warnings);

// Whether any material has a normal map (or a clear-coat normal map), which needs tangents.
bool any_normal_map(const aiScene& scene);

}  // namespace ot
