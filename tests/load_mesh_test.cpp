// load_mesh.cpp: every format octrace promises (OBJ+MTL, PLY ASCII/binary/gzip, glTF,
// GLB), counts checked against the asset list, and bad files as one-line errors; glTF's
// PBR materials, textures (embedded and external, sRGB flags, wraps, KHR_texture_transform)
// and vertex attributes against the files' JSON, written inline where a sample lacks them.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <sys/resource.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "core/sanitizer.h"
#include "image/image.h"
#include "scene/mesh.h"
#include "support/test_scenes.h"

namespace ot {
namespace {

std::string data(const char* name) { return OCTRACE_TEST_DATA_DIR "/" + std::string(name); }

TEST(LoadMesh, ObjCounts) {
  EXPECT_EQ(load_mesh(test::asset("bunny/bunny_336.obj")).faces.size(), 336u);
  EXPECT_EQ(load_mesh(test::asset("deer/deer_1508.obj")).faces.size(), 1508u);
  EXPECT_EQ(load_mesh(test::asset("space/hubble_nasa_7672.obj")).faces.size(), 7672u);
  EXPECT_EQ(load_mesh(test::asset("dragon/dragon_100k.obj")).faces.size(), 100000u);
}

TEST(LoadMesh, ObjWithMtlMaterials) {
  Mesh m = load_mesh(test::asset("cornell/CornellBox-Original.obj"));
  EXPECT_EQ(m.faces.size(), 36u);
  bool red = false, light = false;
  for (const MeshMaterial& mm : m.materials) {
    red = red || (std::abs(mm.diffuse.x - 0.63f) < 1e-4f && std::abs(mm.diffuse.y - 0.065f) < 1e-4f);
    light = light || mm.emission.x > 1.0f;
  }
  EXPECT_TRUE(red);
  EXPECT_TRUE(light);
  ASSERT_EQ(m.face_material.size(), m.faces.size());
}

TEST(LoadMesh, QuadFacesAreTriangulated) { EXPECT_EQ(load_mesh(data("quad_face.obj")).faces.size(), 2u); }

TEST(LoadMesh, PlyAsciiBinaryAndGzip) {
  EXPECT_EQ(load_mesh(test::asset("bunny/bun_zipper_res4.ply")).faces.size(), 948u);
  EXPECT_EQ(load_mesh(test::asset("dragon/dragon_vrip_res4.ply.gz")).faces.size(), 11102u);
  Mesh binary = load_mesh(data("tetra_binary.ply"));
  EXPECT_EQ(binary.faces.size(), 4u);
  Mesh gz = load_mesh(data("tetra_binary.ply.gz"));
  ASSERT_EQ(gz.positions.size(), binary.positions.size());
  for (std::size_t i = 0; i < gz.positions.size(); ++i) EXPECT_EQ(gz.positions[i], binary.positions[i]);
}

TEST(LoadMesh, Gltf) {
  EXPECT_EQ(load_mesh(test::asset("gltf/BoxTextured-glTF/BoxTextured.gltf")).faces.size(), 12u);
  EXPECT_EQ(load_mesh(test::asset("gltf/BoxTextured.glb")).faces.size(), 12u);
  Mesh duck = load_mesh(test::asset("gltf/Duck.glb"));
  EXPECT_EQ(duck.faces.size(), 4212u);
  EXPECT_FALSE(duck.normals.empty());
  EXPECT_EQ(load_mesh(test::asset("gltf/DamagedHelmet.glb")).faces.size(), 15452u);
}

TEST(LoadMesh, FilesWithoutMaterialsGetTheDefaultDiffuse) {
  // assimp makes up a grey of its own per format (0.6 for OBJ, 1.0 for PLY); the scene
  // format's default is 0.8.
  for (const char* file : {"quad_face.obj", "tetra_binary.ply"}) {
    Mesh m = load_mesh(data(file));
    ASSERT_EQ(m.materials.size(), 1u) << file;
    EXPECT_EQ(m.materials[0].diffuse, vec3(0.8f)) << file;
    EXPECT_EQ(m.materials[0].emission, vec3(0.0f)) << file;
  }
}

// The message of loading `file`.
std::string error_of(const std::string& file) {
  try {
    load_mesh(file);
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(LoadMesh, BadFilesAreOneLineErrors) {
  // A PLY cut off in the middle of its vertex list.
  std::string truncated = (std::filesystem::temp_directory_path() / "octrace-truncated.ply").string();
  std::filesystem::copy_file(test::asset("bunny/bun_zipper_res4.ply"), truncated,
                             std::filesystem::copy_options::overwrite_existing);
  std::filesystem::resize_file(truncated, 20000);
  std::vector<std::string> files{truncated};
  for (const char* name :
       {"index_out_of_range.obj", "bad_index.ply", "garbage.obj", "empty.obj", "not_gzip.ply.gz", "no_such_file.obj"}) {
    files.push_back(data(name));
  }
  for (const std::string& file : files) {
    std::string msg = error_of(file);
    EXPECT_EQ(msg.rfind(file, 0), 0u) << file << ": " << msg;  // names the file first
    EXPECT_EQ(msg.find('\n'), std::string::npos) << file << ": " << msg;
    EXPECT_NE(msg, "no error") << file;
  }
  EXPECT_NE(error_of(data("empty.obj")).find("empty"), std::string::npos);
  EXPECT_NE(error_of(data("not_gzip.ply.gz")).find("gzip"), std::string::npos);
  EXPECT_NE(error_of(OCTRACE_TEST_DATA_DIR).find("not a regular file"), std::string::npos);
}

// A 1 KB GLB whose chunk sizes made the importer take 2.2 GB (found by fuzzing): the
// importer's process has an address-space budget, so the file fails fast and small.
// (Not under AddressSanitizer, whose shadow memory rules out such a limit.)
TEST(LoadMesh, ImporterMemoryIsBounded) {
  if (kAddressSanitizer) GTEST_SKIP() << "no address-space budget under AddressSanitizer";
  const std::string file = std::string(OCTRACE_TEST_DATA_DIR) + "/bad/chunk_claims_gigabytes.glb";
  EXPECT_THROW(load_mesh(file), Error);
  struct rusage usage {};
  ASSERT_EQ(getrusage(RUSAGE_CHILDREN, &usage), 0);
  EXPECT_LT(usage.ru_maxrss, 512 * 1024) << "the importer's process grew to " << usage.ru_maxrss << " KB";
}

TEST(LoadMesh, NanAndInfCoordinatesLoadButAreFlaggedLater) {
  // The loader keeps them; GpuScene marks such triangles degenerate (gpu_scene_test).
  Mesh m = load_mesh(data("nan_inf.obj"));
  EXPECT_EQ(m.faces.size(), 4u);
}

// ---- glTF 2.0: PBR materials, textures and vertex attributes ----

const MeshMaterial& material_named(const Mesh& m, const std::string& name) {
  for (const MeshMaterial& mm : m.materials) {
    if (mm.name == name) return mm;
  }
  ADD_FAILURE() << "no material " << name;
  static const MeshMaterial none;
  return none;
}

const TextureImage& image_of(const Mesh& m, const TextureSlot& slot) {
  static const TextureImage none;
  if (!slot.present() || static_cast<std::size_t>(slot.image) >= m.images.size()) {
    ADD_FAILURE() << "slot without an image";
    return none;
  }
  return m.images[static_cast<std::size_t>(slot.image)];
}

// The texel holding glTF uv (u, v) in [0, 1): (0, 0) is the image's top-left corner.
glm::u8vec4 texel_at(const TextureImage& image, float u, float v) {
  const int x = std::min(static_cast<int>(u * image.width), image.width - 1);
  const int y = std::min(static_cast<int>(v * image.height), image.height - 1);
  const std::uint8_t* p = &image.rgba[(static_cast<std::size_t>(y) * image.width + x) * 4];
  return {p[0], p[1], p[2], p[3]};
}

nlohmann::json read_json(const std::string& file) {
  std::ifstream in(file);
  return nlohmann::json::parse(in);
}

TEST(LoadMesh, DamagedHelmetPbrTexturesAndAttributes) {
  Mesh m = load_mesh(test::asset("gltf/DamagedHelmet.glb"));
  ASSERT_FALSE(m.materials.empty());
  for (const MeshMaterial& mm : m.materials) EXPECT_TRUE(mm.pbr) << mm.name;
  const MeshMaterial& mr = material_named(m, "Material_MR");
  const PbrDesc& d = mr.desc;
  ASSERT_TRUE(d.base_color_texture.present());
  ASSERT_TRUE(d.metallic_roughness_texture.present());
  ASSERT_TRUE(d.normal_texture.present());
  ASSERT_TRUE(d.emission_texture.present());
  EXPECT_FALSE(d.clearcoat_normal_texture.present());
  EXPECT_TRUE(image_of(m, d.base_color_texture).srgb);
  EXPECT_FALSE(image_of(m, d.metallic_roughness_texture).srgb);
  EXPECT_FALSE(image_of(m, d.normal_texture).srgb);
  EXPECT_TRUE(image_of(m, d.emission_texture).srgb);
  EXPECT_EQ(m.images.size(), 4u);  // four sources, each used once (the occlusion map is not used)
  for (const TextureImage& image : m.images) {
    EXPECT_EQ(image.width, 2048) << image.name;
    EXPECT_EQ(image.height, 2048) << image.name;
    EXPECT_EQ(image.wrap_s, OT_WRAP_REPEAT);
    EXPECT_EQ(image.rgba.size(), 2048u * 2048u * 4u);
  }
  EXPECT_EQ(d.emission, vec3(1.0f));  // emissiveFactor [1, 1, 1]
  EXPECT_EQ(mr.emission, d.emission);
  EXPECT_EQ(d.alpha_mode, OT_ALPHA_OPAQUE);
  EXPECT_FALSE(d.double_sided);
  ASSERT_EQ(m.texcoords[0].size(), m.positions.size());
  ASSERT_EQ(m.texcoords[1].size(), m.positions.size());  // TEXCOORD_1 is the same accessor
  EXPECT_EQ(m.texcoords[0], m.texcoords[1]);
  for (const glm::vec2& uv : m.texcoords[0]) {  // the accessor's min and max
    ASSERT_TRUE(uv.x >= 0.0024f && uv.x <= 1.0f && uv.y >= 1.0005f && uv.y <= 1.9987f) << uv.x << " " << uv.y;
  }
  ASSERT_EQ(m.tangents.size(), m.positions.size());  // generated: the file has no TANGENT
  std::size_t unit = 0;
  for (std::size_t i = 0; i < m.tangents.size(); ++i) {
    const glm::vec4& t = m.tangents[i];
    ASSERT_TRUE(t.w == 1.0f || t.w == -1.0f || t == glm::vec4(0.0f)) << i;
    if (t.w == 0.0f) continue;
    EXPECT_NEAR(glm::length(vec3(t)), 1.0f, 1e-4f) << i;
    EXPECT_NEAR(glm::dot(vec3(t), glm::normalize(m.normals[i])), 0.0f, 0.02f) << i;
    ++unit;
  }
  EXPECT_GT(unit, m.tangents.size() * 99 / 100);
  EXPECT_TRUE(m.colors.empty());
}

// The images and vertex attributes travel through the child process's answer unchanged.
TEST(LoadMesh, GltfThroughTheChildProcessIsTheSame) {
  const std::string file = test::asset("gltf/BoxTextured-glTF/BoxTextured.gltf");
  Mesh a = load_mesh(file);
  Mesh b = load_mesh_in_process(file);
  EXPECT_EQ(a.positions, b.positions);
  EXPECT_EQ(a.texcoords[0], b.texcoords[0]);
  EXPECT_EQ(a.tangents, b.tangents);
  ASSERT_EQ(a.images.size(), b.images.size());
  for (std::size_t i = 0; i < a.images.size(); ++i) {
    EXPECT_EQ(a.images[i].rgba, b.images[i].rgba);
    EXPECT_EQ(a.images[i].name, b.images[i].name);
    EXPECT_EQ(a.images[i].wrap_s, b.images[i].wrap_s);
  }
  ASSERT_EQ(a.materials.size(), b.materials.size());
  for (std::size_t i = 0; i < a.materials.size(); ++i) {
    EXPECT_EQ(a.materials[i].desc.base_color_texture.image, b.materials[i].desc.base_color_texture.image);
    EXPECT_EQ(a.materials[i].desc.base_color, b.materials[i].desc.base_color);
    EXPECT_EQ(a.materials[i].desc.roughness, b.materials[i].desc.roughness);
  }
}

// TEXCOORD_0 of BoxTextured0.bin as the file stores it (accessor 3).
std::vector<glm::vec2> box_textured_uvs() {
  const std::string dir = test::asset("gltf/BoxTextured-glTF/BoxTextured.gltf");
  nlohmann::json doc = read_json(dir);
  const auto& accessor = doc["accessors"][3];
  const auto& view = doc["bufferViews"][accessor["bufferView"].get<int>()];
  std::ifstream in(std::filesystem::path(dir).parent_path() / "BoxTextured0.bin", std::ios::binary);
  std::string bin((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<glm::vec2> uvs(accessor["count"].get<std::size_t>());
  const std::size_t offset = view["byteOffset"].get<std::size_t>() + accessor["byteOffset"].get<std::size_t>();
  std::memcpy(uvs.data(), bin.data() + offset, uvs.size() * sizeof(glm::vec2));
  return uvs;
}

TEST(LoadMesh, BoxTexturedOrientation) {
  const std::vector<glm::vec2> file_uvs = box_textured_uvs();
  for (const char* file : {"gltf/BoxTextured.glb", "gltf/BoxTextured-glTF/BoxTextured.gltf"}) {
    Mesh m = load_mesh(test::asset(file));
    const MeshMaterial& mm = material_named(m, "Texture");
    ASSERT_TRUE(mm.pbr);
    ASSERT_TRUE(mm.desc.base_color_texture.present()) << file;
    const TextureImage& image = image_of(m, mm.desc.base_color_texture);
    EXPECT_TRUE(image.srgb);
    EXPECT_EQ(image.width, 211);
    EXPECT_EQ(image.height, 211);
    // CesiumLogoFlat.png: the blue upper half of the logo, the green lower half, a light
    // grey margin; as glTF's uv addresses it, v = 0 at the top.
    const glm::u8vec4 top = texel_at(image, 0.5f, 0.25f), bottom = texel_at(image, 0.5f, 0.85f);
    EXPECT_GT(int(top.z), int(top.x) + 40) << file;
    EXPECT_GT(int(bottom.y), int(bottom.x) + 40) << file;
    EXPECT_EQ(texel_at(image, 0.0f, 0.0f), glm::u8vec4(220, 220, 220, 255)) << file;
    // The texture coordinates are the file's own (assimp flips v; the loader flips it back).
    ASSERT_EQ(m.texcoords[0].size(), file_uvs.size()) << file;
    for (std::size_t i = 0; i < file_uvs.size(); ++i) {
      EXPECT_NEAR(m.texcoords[0][i].x, file_uvs[i].x, 1e-6f) << file << " vertex " << i;
      EXPECT_NEAR(m.texcoords[0][i].y, file_uvs[i].y, 1e-6f) << file << " vertex " << i;
    }
    EXPECT_EQ(mm.desc.metallic, 0.0f);
  }
  // The .gltf's sampler: wrapS MIRRORED_REPEAT, wrapT CLAMP_TO_EDGE.
  Mesh m = load_mesh(test::asset("gltf/BoxTextured-glTF/BoxTextured.gltf"));
  const TextureImage& image = image_of(m, material_named(m, "Texture").desc.base_color_texture);
  EXPECT_EQ(image.wrap_s, OT_WRAP_MIRROR);
  EXPECT_EQ(image.wrap_t, OT_WRAP_CLAMP);
  EXPECT_NE(image.name.find("CesiumLogoFlat.png"), std::string::npos);
}

TEST(LoadMesh, TextureTransformAsInTheJson) {
  const std::string file = test::asset("gltf/textureTransform/TextureTransformTest.gltf");
  nlohmann::json doc = read_json(file);
  Mesh m = load_mesh(file);
  std::size_t checked = 0;
  for (const auto& material : doc["materials"]) {
    const auto& info = material["pbrMetallicRoughness"]["baseColorTexture"];
    const MeshMaterial& mm = material_named(m, material["name"].get<std::string>());
    const TextureSlot& slot = mm.desc.base_color_texture;
    ASSERT_TRUE(slot.present()) << mm.name;
    EXPECT_EQ(slot.texcoord, 0u);
    nlohmann::json t =
        info.contains("extensions") ? info["extensions"]["KHR_texture_transform"] : nlohmann::json::object();
    const auto offset = t.value("offset", std::vector<float>{0.0f, 0.0f});
    const auto scale = t.value("scale", std::vector<float>{1.0f, 1.0f});
    EXPECT_NEAR(slot.offset.x, offset[0], 1e-5f) << mm.name;
    EXPECT_NEAR(slot.offset.y, offset[1], 1e-5f) << mm.name;
    EXPECT_NEAR(slot.scale.x, scale[0], 1e-6f) << mm.name;
    EXPECT_NEAR(slot.scale.y, scale[1], 1e-6f) << mm.name;
    EXPECT_NEAR(slot.rotation, t.value("rotation", 0.0f), 1e-6f) << mm.name;
    ++checked;
  }
  EXPECT_EQ(checked, 9u);
  const TextureSlot& all = material_named(m, "All").desc.base_color_texture;  // spelt out
  EXPECT_NEAR(all.offset.x, -0.2f, 1e-5f);
  EXPECT_NEAR(all.offset.y, -0.1f, 1e-5f);
  EXPECT_NEAR(all.rotation, 0.3f, 1e-6f);
  EXPECT_NEAR(all.scale.x, 1.5f, 1e-6f);
  EXPECT_EQ(image_of(m, all).wrap_s, OT_WRAP_CLAMP);  // sampler 0: CLAMP_TO_EDGE both ways
  EXPECT_EQ(image_of(m, all).wrap_t, OT_WRAP_CLAMP);
  // "Correct" has no sampler: REPEAT. Arrow.png is used by three materials: one image.
  EXPECT_EQ(image_of(m, material_named(m, "Correct").desc.base_color_texture).wrap_s, OT_WRAP_REPEAT);
  EXPECT_EQ(material_named(m, "Rotation").desc.base_color_texture.image, all.image);
}

TEST(LoadMesh, ClearCoatAsInTheJson) {
  const std::string file = test::asset("gltf/ClearCoat-glTF/ClearCoatTest.gltf");
  nlohmann::json doc = read_json(file);
  Mesh m = load_mesh(file);
  std::size_t coated = 0;
  for (const auto& material : doc["materials"]) {
    const MeshMaterial& mm = material_named(m, material["name"].get<std::string>());
    ASSERT_TRUE(mm.pbr);
    nlohmann::json cc = material.contains("extensions") && material["extensions"].contains("KHR_materials_clearcoat")
                            ? material["extensions"]["KHR_materials_clearcoat"]
                            : nlohmann::json::object();
    EXPECT_NEAR(mm.desc.clearcoat, cc.value("clearcoatFactor", 0.0f), 1e-6f) << mm.name;
    if (cc.value("clearcoatFactor", 0.0f) > 0.0f) {
      EXPECT_NEAR(mm.desc.clearcoat_roughness, cc.value("clearcoatRoughnessFactor", 0.0f), 1e-6f) << mm.name;
    }
    EXPECT_EQ(mm.desc.clearcoat_normal_texture.present(), cc.contains("clearcoatNormalTexture")) << mm.name;
    EXPECT_EQ(mm.desc.clearcoat_texture.present(), cc.contains("clearcoatTexture")) << mm.name;
    EXPECT_EQ(mm.desc.clearcoat_roughness_texture.present(), cc.contains("clearcoatRoughnessTexture")) << mm.name;
    const auto& pbr = material["pbrMetallicRoughness"];
    EXPECT_NEAR(mm.desc.roughness, pbr.value("roughnessFactor", 1.0f), 1e-6f) << mm.name;
    EXPECT_EQ(mm.desc.alpha_mode, material.value("alphaMode", "OPAQUE") == "BLEND" ? OT_ALPHA_BLEND : OT_ALPHA_OPAQUE);
    coated += mm.desc.clearcoat > 0.0f ? 1 : 0;
  }
  EXPECT_GE(coated, 5u);
  EXPECT_NEAR(material_named(m, "Simple_Coated").desc.clearcoat_roughness, 0.03f, 1e-6f);
  const MeshMaterial& coat_normal = material_named(m, "CoatNorm_Coated");
  ASSERT_TRUE(coat_normal.desc.clearcoat_normal_texture.present());
  EXPECT_FALSE(image_of(m, coat_normal.desc.clearcoat_normal_texture).srgb);
  EXPECT_FALSE(image_of(m, material_named(m, "Partial_Coated").desc.clearcoat_texture).srgb);
  EXPECT_FALSE(image_of(m, material_named(m, "RoughVariations_Coated").desc.clearcoat_roughness_texture).srgb);
  ASSERT_EQ(m.tangents.size(), m.positions.size());  // normal maps, no TANGENT in the file
}

// A scratch folder for files a test writes, removed afterwards.
class ScratchDir {
public:
  explicit ScratchDir(const std::string& name)
      : dir_(std::filesystem::temp_directory_path() / ("octrace-load-mesh-" + name)) {
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  std::string write(const std::string& name, const std::string& contents) const {
    std::ofstream out(dir_ / name, std::ios::binary);
    out << contents;
    return (dir_ / name).string();
  }

private:
  std::filesystem::path dir_;
};

std::string base64(const std::string& bytes) {
  static const char* kDigits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::size_t n = std::min<std::size_t>(3, bytes.size() - i);
    std::uint32_t v = 0;
    for (std::size_t j = 0; j < 3; ++j) v = (v << 8) | (j < n ? std::uint8_t(bytes[i + j]) : 0u);
    for (std::size_t j = 0; j < 4; ++j) out += j <= n ? kDigits[(v >> (18 - 6 * j)) & 63] : '=';
  }
  return out;
}

template <class T>
void append(std::string& bin, std::initializer_list<T> values) {
  for (T v : values) bin.append(reinterpret_cast<const char*>(&v), sizeof(T));
}

// Two triangles: one at z = 0 with material 0, COLOR_0 (RGBA) and TEXCOORD_0, one at z = 1
// with material 1 and neither.
nlohmann::json two_triangle_gltf() {
  std::string bin;
  append<float>(bin, {0, 0, 0, 1, 0, 0, 0, 1, 0});                  // 0: positions, z = 0
  append<float>(bin, {0, 0, 1, 1, 0, 1, 0, 1, 1});                  // 36: positions, z = 1
  append<float>(bin, {0, 0, 1, 0, 0, 1, 0, 0, 1});                  // 72: normals (one set for both)
  append<float>(bin, {0.25f, 0.75f, 1, 0, 0, 1});                   // 108: uvs
  append<float>(bin, {1, 0, 0, 1, 0, 1, 0, 0.5f, 0, 0, 1, 0.25f});  // 132: colours
  using nlohmann::json;
  json views = json::array();
  for (auto [offset, length] : {std::pair{0, 36}, {36, 36}, {72, 36}, {108, 24}, {132, 48}})
    views.push_back({{"buffer", 0}, {"byteOffset", offset}, {"byteLength", length}});
  json accessors = json::array();
  for (auto [view, type] : {std::pair{0, "VEC3"}, {1, "VEC3"}, {2, "VEC3"}, {3, "VEC2"}, {4, "VEC4"}})
    accessors.push_back({{"bufferView", view}, {"componentType", 5126}, {"count", 3}, {"type", type}});
  accessors[0]["min"] = {0, 0, 0};
  accessors[0]["max"] = {1, 1, 0};
  accessors[1]["min"] = {0, 0, 1};
  accessors[1]["max"] = {1, 1, 1};
  json doc = {
      {"asset", {{"version", "2.0"}}},
      {"buffers", {{{"byteLength", bin.size()}, {"uri", "data:application/octet-stream;base64," + base64(bin)}}}},
      {"bufferViews", views},
      {"accessors", accessors},
      {"nodes", {{{"mesh", 0}}}},
      {"scenes", {{{"nodes", {0}}}}},
      {"scene", 0}};
  doc["meshes"] = {
      {{"primitives",
        {{{"attributes", {{"POSITION", 0}, {"NORMAL", 2}, {"TEXCOORD_0", 3}, {"COLOR_0", 4}}}, {"material", 0}},
         {{"attributes", {{"POSITION", 1}, {"NORMAL", 2}}}, {"material", 1}}}}}};
  doc["materials"] = {{{"name", "glass"},
                       {"alphaMode", "MASK"},
                       {"alphaCutoff", 0.3},
                       {"doubleSided", true},
                       {"emissiveFactor", {0.5, 0.25, 1.0}},
                       {"pbrMetallicRoughness",
                        {{"baseColorFactor", {0.2, 0.4, 0.6, 0.8}}, {"metallicFactor", 0.1}, {"roughnessFactor", 0.7}}},
                       {"extensions",
                        {{"KHR_materials_ior", {{"ior", 1.33}}},
                         {"KHR_materials_transmission", {{"transmissionFactor", 0.9}}},
                         {"KHR_materials_emissive_strength", {{"emissiveStrength", 4.0}}}}}},
                      {{"name", "blend"}, {"alphaMode", "BLEND"}}};
  doc["extensionsUsed"] = {"KHR_materials_ior", "KHR_materials_transmission", "KHR_materials_emissive_strength"};
  return doc;
}

TEST(LoadMesh, GltfMaterialExtensionsAlphaAndColors) {
  ScratchDir dir("extensions");
  Mesh m = load_mesh(dir.write("two.gltf", two_triangle_gltf().dump()));
  const PbrDesc& glass = material_named(m, "glass").desc;
  EXPECT_EQ(glass.alpha_mode, OT_ALPHA_MASK);
  EXPECT_FLOAT_EQ(glass.alpha_cutoff, 0.3f);
  EXPECT_TRUE(glass.double_sided);
  EXPECT_EQ(glass.base_color, glm::vec4(0.2f, 0.4f, 0.6f, 0.8f));
  EXPECT_FLOAT_EQ(glass.metallic, 0.1f);
  EXPECT_FLOAT_EQ(glass.roughness, 0.7f);
  EXPECT_FLOAT_EQ(glass.ior, 1.33f);
  EXPECT_FLOAT_EQ(glass.transmission, 0.9f);
  EXPECT_EQ(glass.emission, vec3(2.0f, 1.0f, 4.0f));  // emissiveFactor x emissiveStrength
  EXPECT_EQ(material_named(m, "glass").emission, vec3(2.0f, 1.0f, 4.0f));
  EXPECT_EQ(material_named(m, "glass").diffuse, vec3(0.2f, 0.4f, 0.6f));
  const PbrDesc& blend = material_named(m, "blend").desc;
  EXPECT_EQ(blend.alpha_mode, OT_ALPHA_BLEND);
  EXPECT_FALSE(blend.double_sided);
  EXPECT_FLOAT_EQ(blend.ior, 1.5f);
  EXPECT_EQ(blend.emission, vec3(0.0f));
  // Attributes: the z = 0 triangle's as given, the z = 1 triangle's the defaults.
  ASSERT_EQ(m.positions.size(), 6u);
  ASSERT_EQ(m.colors.size(), 6u);
  ASSERT_EQ(m.texcoords[0].size(), 6u);
  EXPECT_TRUE(m.texcoords[1].empty());
  EXPECT_TRUE(m.tangents.empty());  // no normal map
  const glm::vec4 colors[3] = {{1, 0, 0, 1}, {0, 1, 0, 0.5f}, {0, 0, 1, 0.25f}};
  const glm::vec2 uvs[3] = {{0.25f, 0.75f}, {1, 0}, {0, 1}};
  for (std::size_t i = 0; i < 6; ++i) {
    const vec3 p = m.positions[i];
    if (p.z == 1.0f) {
      EXPECT_EQ(m.colors[i], glm::vec4(1.0f));
      EXPECT_EQ(m.texcoords[0][i], glm::vec2(0.0f));
      continue;
    }
    const int k = p.x == 1.0f ? 1 : (p.y == 1.0f ? 2 : 0);
    EXPECT_EQ(m.colors[i], colors[k]) << i;
    EXPECT_EQ(m.texcoords[0][i], uvs[k]) << i;
  }
}

TEST(LoadMesh, GltfRgbVertexColorsHaveAlphaOne) {
  nlohmann::json doc = two_triangle_gltf();
  doc["accessors"][4]["type"] = "VEC3";  // the first 36 bytes of the colours as RGB
  ScratchDir dir("rgb");
  Mesh m = load_mesh(dir.write("rgb.gltf", doc.dump()));
  ASSERT_EQ(m.colors.size(), 6u);
  for (std::size_t i = 0; i < 6; ++i) {
    if (m.positions[i] == vec3(1, 0, 0)) {
      EXPECT_EQ(m.colors[i], glm::vec4(1, 0, 1, 1));
    }
    if (m.positions[i] == vec3(0, 1, 0)) {
      EXPECT_EQ(m.colors[i], glm::vec4(0, 0.5f, 0, 1));
    }
  }
}

// TANGENT from the file: xyz as given (unit), w the bitangent's sign as given.
TEST(LoadMesh, GltfFileTangentsKeepTheirSign) {
  nlohmann::json doc = two_triangle_gltf();
  std::string bin;
  append<float>(bin, {1, 0, 0, 1, 0, 1, 0, -1, 1, 0, 0, -1});
  doc["buffers"].push_back(
      {{"byteLength", bin.size()}, {"uri", "data:application/octet-stream;base64," + base64(bin)}});
  doc["bufferViews"].push_back({{"buffer", 1}, {"byteOffset", 0}, {"byteLength", bin.size()}});
  doc["accessors"].push_back({{"bufferView", 5}, {"componentType", 5126}, {"count", 3}, {"type", "VEC4"}});
  doc["meshes"][0]["primitives"][0]["attributes"]["TANGENT"] = 5;
  ScratchDir dir("tangents");
  Mesh m = load_mesh(dir.write("tangents.gltf", doc.dump()));
  ASSERT_EQ(m.tangents.size(), 6u);
  for (std::size_t i = 0; i < 6; ++i) {
    const vec3 p = m.positions[i];
    glm::vec4 want(0.0f);  // the z = 1 triangle has none
    if (p == vec3(0, 0, 0)) want = {1, 0, 0, 1};
    if (p == vec3(1, 0, 0)) want = {0, 1, 0, -1};
    if (p == vec3(0, 1, 0)) want = {1, 0, 0, -1};
    EXPECT_EQ(m.tangents[i], want) << i;
  }
}

// The two-triangle file with a base-colour texture of image source `image`.
nlohmann::json textured(const nlohmann::json& image) {
  nlohmann::json doc = two_triangle_gltf();
  doc["images"] = {image};
  doc["textures"] = {{{"source", 0}}};
  doc["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"] = {{"index", 0}};
  return doc;
}

std::string load_error(const std::string& file) {
  try {
    load_mesh(file);
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

void expect_one_line_naming(const std::string& msg, const std::string& model, const std::string& texture) {
  EXPECT_EQ(msg.rfind(model + ": ", 0), 0u) << msg;
  EXPECT_NE(msg.find(texture), std::string::npos) << msg;
  EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
}

TEST(LoadMesh, BadTexturesAreOneLineErrorsNamingThem) {
  ScratchDir dir("bad-textures");
  const std::string missing = dir.write("missing.gltf", textured({{"uri", "no-such-texture.png"}}).dump());
  std::string msg = load_error(missing);
  expect_one_line_naming(msg, missing, "no-such-texture.png");
  EXPECT_NE(msg.find("not found"), std::string::npos) << msg;

  dir.write("corrupt.png", std::string("\x89PNG\r\n\x1a\n", 8) + "this is not an image at all");
  const std::string corrupt = dir.write("corrupt.gltf", textured({{"uri", "corrupt.png"}}).dump());
  expect_one_line_naming(load_error(corrupt), corrupt, "corrupt.png");

  const std::string embedded =
      dir.write("embedded.gltf", textured({{"uri", "data:image/png;base64," + base64("not a png either")}}).dump());
  expect_one_line_naming(load_error(embedded), embedded, "image 0");

  // A PNG whose header claims 20000 x 20000 texels is refused before it is decoded.
  std::string huge("\x89PNG\r\n\x1a\n\0\0\0\x0dIHDR\0\0\x4e\x20\0\0\x4e\x20\x08\x06\0\0\0", 29);
  dir.write("huge.png", huge + std::string(64, '\0'));
  const std::string oversized = dir.write("huge.gltf", textured({{"uri", "huge.png"}}).dump());
  msg = load_error(oversized);
  expect_one_line_naming(msg, oversized, "huge.png");
  EXPECT_NE(msg.find("20000x20000"), std::string::npos) << msg;
}

// KHR_texture_transform's own texCoord overrides its textureInfo's (which the importer
// alone would use), in the core material's textures and in an extension's.
TEST(LoadMesh, TextureTransformTexCoordOverridesTheTextureInfos) {
  ScratchDir dir("texcoord");
  std::ifstream in(test::asset("gltf/BoxTextured-glTF/CesiumLogoFlat.png"), std::ios::binary);
  dir.write("logo.png", std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>()));
  nlohmann::json doc = textured({{"uri", "logo.png"}});
  doc["meshes"][0]["primitives"][0]["attributes"]["TEXCOORD_1"] = 3;
  auto transformed = [](int texcoord, const nlohmann::json& transform) {
    return nlohmann::json{{"index", 0}, {"texCoord", texcoord}, {"extensions", {{"KHR_texture_transform", transform}}}};
  };
  nlohmann::json& glass = doc["materials"][0];
  glass["pbrMetallicRoughness"]["baseColorTexture"] = transformed(0, {{"texCoord", 1}, {"scale", {2, 2}}});
  glass["emissiveTexture"] = transformed(1, {{"texCoord", 0}});
  glass["normalTexture"] = transformed(1, {{"offset", {0.5, 0}}});  // no override: TEXCOORD_1 stays
  glass["pbrMetallicRoughness"]["metallicRoughnessTexture"] = transformed(0, {{"texCoord", 2}});
  glass["extensions"]["KHR_materials_clearcoat"] = {{"clearcoatFactor", 1},
                                                    {"clearcoatNormalTexture", transformed(0, {{"texCoord", 1}})}};
  doc["extensionsUsed"].push_back("KHR_texture_transform");
  doc["extensionsUsed"].push_back("KHR_materials_clearcoat");
  Mesh m = load_mesh(dir.write("texcoord.gltf", doc.dump()));
  const PbrDesc& d = material_named(m, "glass").desc;
  ASSERT_TRUE(d.base_color_texture.present());
  EXPECT_EQ(d.base_color_texture.texcoord, 1u);
  EXPECT_EQ(d.base_color_texture.scale, glm::vec2(2.0f));  // the rest of the transform as before
  EXPECT_EQ(d.emission_texture.texcoord, 0u);
  EXPECT_EQ(d.normal_texture.texcoord, 1u);
  EXPECT_NEAR(d.normal_texture.offset.x, 0.5f, 1e-6f);
  EXPECT_EQ(d.clearcoat_normal_texture.texcoord, 1u);
  // TEXCOORD_2, which octrace does not read: TEXCOORD_0 instead, and a warning that says so.
  EXPECT_EQ(d.metallic_roughness_texture.texcoord, 0u);
  bool warned = false;
  for (const std::string& w : m.material_warnings) warned = warned || w.find("TEXCOORD_2") != std::string::npos;
  EXPECT_TRUE(warned);
  ASSERT_EQ(m.texcoords[1].size(), m.positions.size());
}

// An external OpenEXR image is read by read_exr as linear floats: not sRGB in the base
// colour slot, values above 1 kept, through the child process; a corrupt one is an error
// naming the model and the file.
TEST(LoadMesh, GltfExternalExrImagesAreLinearFloats) {
  ScratchDir dir("exr");
  Image img(2, 1);
  img.at(0, 0) = vec3(0.25f, 2.5f, 0.0f);
  img.at(1, 0) = vec3(1.0f, 0.5f, 8.0f);
  write_image(dir.write("t.exr", ""), img);
  Mesh m = load_mesh(dir.write("exr.gltf", textured({{"uri", "t.exr"}}).dump()));
  const TextureImage& image = image_of(m, material_named(m, "glass").desc.base_color_texture);
  ASSERT_TRUE(image.is_float());
  EXPECT_FALSE(image.srgb);
  EXPECT_TRUE(image.rgba.empty());
  EXPECT_EQ(image.rgba_float, (std::vector<float>{0.25f, 2.5f, 0.0f, 1.0f, 1.0f, 0.5f, 8.0f, 1.0f}));
  dir.write("corrupt.exr", "not an EXR file");
  const std::string corrupt = dir.write("corrupt.gltf", textured({{"uri", "corrupt.exr"}}).dump());
  const std::string msg = load_error(corrupt);
  expect_one_line_naming(msg, corrupt, "corrupt.exr");
  EXPECT_NE(msg.find("cannot read EXR"), std::string::npos) << msg;
}

// glTF URIs are percent-encoded: "my%20logo.png" is the file "my logo.png".
TEST(LoadMesh, GltfTextureUrisArePercentDecoded) {
  ScratchDir dir("percent");
  std::ifstream in(test::asset("gltf/BoxTextured-glTF/CesiumLogoFlat.png"), std::ios::binary);
  dir.write("my logo.png", std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>()));
  Mesh m = load_mesh(dir.write("percent.gltf", textured({{"uri", "my%20logo.png"}}).dump()));
  const TextureImage& image = image_of(m, material_named(m, "glass").desc.base_color_texture);
  EXPECT_EQ(image.width, 211);
  EXPECT_NE(image.name.find("my logo.png"), std::string::npos) << image.name;
}

TEST(LoadMesh, ObjWithTextureStaysWithoutPbrAndWarns) {
  ScratchDir dir("obj-texture");
  dir.write("tex.mtl", "newmtl painted\nKd 0.5 0.25 0.125\nmap_Kd checker.png\n");
  const std::string obj = dir.write(
      "tex.obj", "mtllib tex.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nusemtl painted\nf 1/1 2/2 3/3\n");
  Mesh m = load_mesh(obj);
  const MeshMaterial& mm = material_named(m, "painted");
  EXPECT_FALSE(mm.pbr);
  EXPECT_EQ(mm.diffuse, vec3(0.5f, 0.25f, 0.125f));
  EXPECT_TRUE(m.images.empty());
  EXPECT_TRUE(m.texcoords[0].empty());
  ASSERT_EQ(m.material_warnings.size(), 1u);
  EXPECT_NE(m.material_warnings[0].find("textures of 1 material(s) are not used"), std::string::npos);
}

}  // namespace
}  // namespace ot
