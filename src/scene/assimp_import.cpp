// assimp's import and its scene made into a Mesh. Importer messages are collected while a
// file imports (warnings, or material warnings for those about its materials). For glTF
// 2.0 files: the JSON is read first (gltf_json.h) and, where the importer would miss
// something, a rewritten copy is what it reads; tangents are generated where a material
// has a normal map and the file has none; texture coordinates are turned back to glTF's
// convention (the importer flips v).
#include "scene/assimp_import.h"

#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <fmt/format.h>

#include <assimp/DefaultIOSystem.h>
#include <assimp/MemoryIOWrapper.h>
#include <algorithm>
#include <array>
#include <assimp/DefaultLogger.hpp>
#include <assimp/Importer.hpp>
#include <assimp/LogStream.hpp>
#include <cstring>
#include <memory>

#include "core/error.h"
#include "core/file.h"
#include "scene/gltf_json.h"
#include "scene/gltf_material.h"

namespace ot {
namespace {

// ValidateDataStructure checks what the reader produced (face indices in range, pointers
// set) before the other steps use it; Debian's assimp does not do that unless asked.
constexpr unsigned kImportFlags =
    aiProcess_ValidateDataStructure | aiProcess_Triangulate | aiProcess_SortByPType | aiProcess_PreTransformVertices;

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

bool is_ply(const std::string& file) {
  const std::string f = lower(file);
  return f.ends_with(".ply") || f.ends_with(".ply.gz");
}

bool is_gltf_extension(const std::string& extension) {
  const std::string e = lower(extension);
  return e == "gltf" || e == "glb" || e == ".gltf" || e == ".glb";
}

vec3 color(const aiMaterial& m, const char* key, unsigned type, unsigned index, vec3 fallback) {
  aiColor4D c;
  if (m.Get(key, type, index, c) != AI_SUCCESS) return fallback;
  return {c.r, c.g, c.b};
}

// A material of the formats without PBR. `ply`: the file is PLY, which has no materials;
// assimp gives it an unnamed white one.
MeshMaterial convert_material(const aiMaterial& m, unsigned index, bool ply) {
  MeshMaterial out;
  aiString name;
  const bool named = m.Get(AI_MATKEY_NAME, name) == AI_SUCCESS && name.length > 0;
  out.name = named ? name.C_Str() : fmt::format("material{}", index);
  // What assimp makes up for a file without materials (its grey differs by format: 0.6
  // for OBJ, white for PLY): the scene format's default diffuse instead.
  if (out.name == AI_DEFAULT_MATERIAL_NAME || (ply && !named)) return out;
  out.diffuse = color(m, AI_MATKEY_BASE_COLOR, color(m, AI_MATKEY_COLOR_DIFFUSE, vec3(0.8f)));
  out.emission = color(m, AI_MATKEY_COLOR_EMISSIVE, vec3(0.0f));
  float strength = 1.0f;
  if (m.Get(AI_MATKEY_EMISSIVE_INTENSITY, strength) == AI_SUCCESS && std::isfinite(strength)) out.emission *= strength;
  if (!finite(out.diffuse)) out.diffuse = vec3(0.8f);
  if (!finite(out.emission)) out.emission = vec3(0.0f);
  return out;
}

// Triangles with the same three corners in the same cyclic order as an earlier one (a
// reversed copy is a back face, not a repeat); faces of no area (coinciding or collinear
// corners) are left to the degenerate-triangle count.
std::size_t count_repeated_faces(const Mesh& mesh) {
  using Key = std::array<std::uint32_t, 9>;
  std::vector<Key> keys;
  keys.reserve(mesh.faces.size());
  for (const glm::uvec3& f : mesh.faces) {
    std::array<std::array<std::uint32_t, 3>, 3> corner;
    for (int k = 0; k < 3; ++k) {
      for (int c = 0; c < 3; ++c) std::memcpy(&corner[k][c], &mesh.positions[f[k]][c], sizeof(float));
    }
    if (degenerate_triangle(mesh.positions[f[0]], mesh.positions[f[1]], mesh.positions[f[2]])) continue;
    int first = 0;
    for (int k = 1; k < 3; ++k) {
      if (corner[k] < corner[first]) first = k;
    }
    Key key;
    for (int k = 0; k < 3; ++k) {
      for (int c = 0; c < 3; ++c) key[3 * k + c] = corner[(first + k) % 3][c];
    }
    keys.push_back(key);
  }
  std::sort(keys.begin(), keys.end());
  std::size_t repeated = 0;
  for (std::size_t i = 1; i < keys.size(); ++i) repeated += keys[i] == keys[i - 1] ? 1 : 0;
  return repeated;
}

// Whether a material has colour or emission textures, which the formats without PBR do not use.
bool has_textures(const aiMaterial& m) {
  return m.GetTextureCount(aiTextureType_BASE_COLOR) + m.GetTextureCount(aiTextureType_DIFFUSE) +
             m.GetTextureCount(aiTextureType_EMISSIVE) + m.GetTextureCount(aiTextureType_EMISSION_COLOR) >
         0;
}

// At most this many warnings about a glTF file's materials, and one that counts the rest.
constexpr std::size_t kMaxMaterialWarnings = 8;

// What is known of the file before its scene converts.
struct Source {
  std::string name;
  bool gltf = false;
  GltfJsonFacts json;
};

void convert_materials(const aiScene& scene, const Source& source, Mesh& mesh) {
  std::size_t textured = 0;
  const bool ply = is_ply(source.name);
  GltfImages images(scene, source.name, mesh.images);
  std::vector<std::string> gltf_warnings;
  for (unsigned i = 0; i < scene.mNumMaterials; ++i) {
    if (!scene.mMaterials || !scene.mMaterials[i]) throw Error(source.name, "the importer returned a broken material");
    if (source.gltf) {
      mesh.materials.push_back(convert_gltf_material(*scene.mMaterials[i], i, images, gltf_warnings));
      continue;
    }
    mesh.materials.push_back(convert_material(*scene.mMaterials[i], i, ply));
    textured += has_textures(*scene.mMaterials[i]) ? 1 : 0;
  }
  for (std::size_t i = 0; i < gltf_warnings.size() && i < kMaxMaterialWarnings; ++i)
    mesh.material_warnings.push_back(source.name + ": " + gltf_warnings[i]);
  if (gltf_warnings.size() > kMaxMaterialWarnings) {
    mesh.material_warnings.push_back(fmt::format("{}: and {} more problems with its materials", source.name,
                                                 gltf_warnings.size() - kMaxMaterialWarnings));
  }
  if (textured > 0) {
    mesh.material_warnings.push_back(
        fmt::format("{}: the textures of {} material(s) are not used (octrace has none): colour and emission come "
                    "from the materials' factors",
                    source.name, textured));
  }
  if (mesh.materials.empty()) mesh.materials.push_back({"default", vec3(0.8f), vec3(0.0f), false, {}});
}

// The per-vertex attributes of one aiMesh appended to the Mesh (glTF files only). Each of
// the Mesh's attribute vectors is empty when no submesh has that attribute; otherwise a
// submesh without it gets the defaults: texture coordinates (0, 0), colour (1, 1, 1, 1),
// tangent (0, 0, 0, 0).
struct Attributes {
  bool uv[2] = {false, false};
  bool tangents = false;
  bool colors = false;
  bool rgb_colors = false;  // every COLOR_0 in the file is RGB: the importer's alpha 0 means 1
};

Attributes attributes_of(const aiScene& scene, const Source& source) {
  Attributes a;
  if (!source.gltf) return a;
  for (unsigned i = 0; i < scene.mNumMeshes; ++i) {
    const aiMesh& m = *scene.mMeshes[i];
    if (!(m.mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) continue;
    for (unsigned c = 0; c < 2; ++c) a.uv[c] = a.uv[c] || m.HasTextureCoords(c);
    a.tangents = a.tangents || (m.HasTangentsAndBitangents() && m.HasNormals());
    a.colors = a.colors || m.HasVertexColors(0);
  }
  a.rgb_colors = source.json.rgb_colors > 0;
  return a;
}

glm::vec4 tangent_of(const aiMesh& m, unsigned v) {
  const vec3 n(m.mNormals[v].x, m.mNormals[v].y, m.mNormals[v].z);
  const vec3 t(m.mTangents[v].x, m.mTangents[v].y, m.mTangents[v].z);
  const vec3 b(m.mBitangents[v].x, m.mBitangents[v].y, m.mBitangents[v].z);
  const float length = glm::length(t);
  if (!finite(n) || !finite(t) || !finite(b) || !(length > 0.0f) || !std::isfinite(length)) return glm::vec4(0.0f);
  return glm::vec4(t / length, glm::dot(glm::cross(n, t), b) < 0.0f ? -1.0f : 1.0f);
}

void append_attributes(const aiMesh& m, const Attributes& a, Mesh& mesh) {
  for (unsigned c = 0; c < 2; ++c) {
    if (!a.uv[c]) continue;
    for (unsigned v = 0; v < m.mNumVertices; ++v) {
      const bool has = m.HasTextureCoords(c);
      mesh.texcoords[c].emplace_back(has ? m.mTextureCoords[c][v].x : 0.0f,
                                     has ? 1.0f - m.mTextureCoords[c][v].y : 0.0f);  // the importer's v is 1 - v
    }
  }
  if (a.tangents) {
    const bool has = m.HasTangentsAndBitangents() && m.HasNormals();
    for (unsigned v = 0; v < m.mNumVertices; ++v) mesh.tangents.push_back(has ? tangent_of(m, v) : glm::vec4(0.0f));
  }
  if (a.colors) {
    const bool has = m.HasVertexColors(0);
    for (unsigned v = 0; v < m.mNumVertices; ++v) {
      glm::vec4 c(1.0f);
      if (has) c = glm::vec4(m.mColors[0][v].r, m.mColors[0][v].g, m.mColors[0][v].b, m.mColors[0][v].a);
      if (has && a.rgb_colors) c.w = 1.0f;
      for (int k = 0; k < 4; ++k) c[k] = std::isfinite(c[k]) ? c[k] : 1.0f;
      mesh.colors.push_back(c);
    }
  }
}

void check_meshes(const aiScene& scene, const std::string& name) {
  if (scene.mNumMeshes > 0 && !scene.mMeshes) throw Error(name, "the importer returned a broken scene");
  for (unsigned i = 0; i < scene.mNumMeshes; ++i) {
    const aiMesh* m = scene.mMeshes[i];
    // Debian's assimp does not validate its output unless asked to; never trust a pointer.
    if (!m || (m->mNumVertices > 0 && !m->mVertices) || (m->mNumFaces > 0 && !m->mFaces))
      throw Error(name, fmt::format("the importer returned a broken mesh {}", i));
  }
}

void reserve(const aiScene& scene, const Attributes& a, bool all_normals, const std::string& name, Mesh& mesh) {
  std::size_t vertex_total = 0;
  std::size_t face_total = 0;
  for (unsigned i = 0; i < scene.mNumMeshes; ++i) {
    vertex_total += scene.mMeshes[i]->mNumVertices;
    face_total += scene.mMeshes[i]->mNumFaces;
  }
  if (vertex_total >= 0xFFFFFFFFu || face_total >= 0xFFFFFFFFu)
    throw Error(name, "more than 4 billion vertices or faces");
  mesh.positions.reserve(vertex_total);
  mesh.faces.reserve(face_total);
  mesh.face_material.reserve(face_total);
  if (all_normals) mesh.normals.reserve(vertex_total);
  for (unsigned c = 0; c < 2; ++c) mesh.texcoords[c].reserve(a.uv[c] ? vertex_total : 0);
  mesh.tangents.reserve(a.tangents ? vertex_total : 0);
  mesh.colors.reserve(a.colors ? vertex_total : 0);
}

void append_faces(const aiMesh& m, unsigned i, std::uint32_t base, std::uint32_t material, const std::string& name,
                  Mesh& mesh) {
  for (unsigned f = 0; f < m.mNumFaces; ++f) {
    const aiFace& face = m.mFaces[f];
    if (face.mNumIndices != 3) continue;  // points and lines carry no surface
    if (!face.mIndices) throw Error(name, fmt::format("face {} of mesh {} has no indices", f, i));
    for (unsigned k = 0; k < 3; ++k) {
      if (face.mIndices[k] >= m.mNumVertices) {
        throw Error(
            name, fmt::format("face {} of mesh {} refers to vertex {} of {}", f, i, face.mIndices[k], m.mNumVertices));
      }
    }
    mesh.faces.emplace_back(base + face.mIndices[0], base + face.mIndices[1], base + face.mIndices[2]);
    mesh.face_material.push_back(material);
  }
}

void convert_geometry(const aiScene& scene, const Source& source, Mesh& mesh) {
  const std::string& name = source.name;
  check_meshes(scene, name);
  bool all_normals = scene.mNumMeshes > 0;
  for (unsigned i = 0; i < scene.mNumMeshes; ++i) all_normals = all_normals && scene.mMeshes[i]->HasNormals();
  const Attributes attributes = attributes_of(scene, source);
  reserve(scene, attributes, all_normals, name, mesh);
  for (unsigned i = 0; i < scene.mNumMeshes; ++i) {
    const aiMesh& m = *scene.mMeshes[i];
    if (!(m.mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) continue;
    const auto base = static_cast<std::uint32_t>(mesh.positions.size());
    const std::uint32_t material = m.mMaterialIndex < mesh.materials.size() ? m.mMaterialIndex : 0u;
    for (unsigned v = 0; v < m.mNumVertices; ++v) {
      mesh.positions.emplace_back(m.mVertices[v].x, m.mVertices[v].y, m.mVertices[v].z);
      if (all_normals) mesh.normals.emplace_back(m.mNormals[v].x, m.mNormals[v].y, m.mNormals[v].z);
    }
    append_attributes(m, attributes, mesh);
    append_faces(m, i, base, material, name, mesh);
  }
  if (mesh.faces.empty()) throw Error(name, "holds no triangles");
}

Mesh convert(const aiScene& scene, const Source& source) {
  Mesh mesh;
  convert_materials(scene, source, mesh);
  convert_geometry(scene, source, mesh);
  if (std::size_t repeated = count_repeated_faces(mesh); repeated > 0) {
    warn(fmt::format("{}: {} triangles repeat an earlier triangle (same corners, same winding); they are kept",
                     source.name, repeated));
  }
  if (source.json.rgb_colors > 0 && source.json.rgba_colors > 0 && !mesh.colors.empty()) {
    mesh.material_warnings.push_back(fmt::format(
        "{}: its primitives mix RGB and RGBA vertex colours (COLOR_0), which the importer does not tell apart: "
        "the alpha of every vertex colour is taken as 1",
        source.name));
  }
  return mesh;
}

// What assimp logs as warnings and errors while it imports one file. An import that
// succeeds anyway (faces dropped, a missing MTL file, ...) gets a warning saying so. The
// messages about the file's materials (a missing MTL file, an unknown material) are kept
// apart: they matter only to a scene that uses the file's materials.
struct ImporterMessages {
  struct Kind {
    std::size_t count = 0;
    std::string first;
  };
  Kind geometry, materials;
};

bool about_materials(const std::string& message) { return lower(message).find("material") != std::string::npos; }

class MessageStream : public Assimp::LogStream {
public:
  explicit MessageStream(ImporterMessages* out) : out_(out) {}
  void write(const char* message) override {
    // assimp logs this as an error for valid OBJ files whose faces come before any "o" or
    // "g" line; it loses nothing.
    if (std::strstr(message, "No object detected to attach a new mesh instance")) return;
    std::string m = message;
    ImporterMessages::Kind& kind = about_materials(m) ? out_->materials : out_->geometry;
    if (kind.count++ > 0) return;
    // "Warn,  T0: text" / "Error, T0: text"
    if (auto colon = m.find(": "); colon != std::string::npos && colon < 16) m.erase(0, colon + 2);
    std::replace(m.begin(), m.end(), '\n', ' ');
    std::replace(m.begin(), m.end(), '\r', ' ');
    while (!m.empty() && m.back() == ' ') m.pop_back();
    if (m.size() > 200) m = m.substr(0, 197) + "...";
    kind.first = m;
  }

private:
  ImporterMessages* out_;
};

// Installs the collecting logger for one import. assimp's logger is global, which is fine
// where imports run: in load_mesh's child process, or in a single-threaded caller.
class ScopedImporterLog {
public:
  ScopedImporterLog() {
    if (!Assimp::DefaultLogger::isNullLogger()) return;  // the caller's own logger: leave it
    Assimp::DefaultLogger::create("", Assimp::Logger::NORMAL, 0);
    Assimp::DefaultLogger::get()->attachStream(new MessageStream(&messages),
                                               Assimp::Logger::Warn | Assimp::Logger::Err);
    owned_ = true;
  }
  ~ScopedImporterLog() {
    if (owned_) Assimp::DefaultLogger::kill();
  }
  ScopedImporterLog(const ScopedImporterLog&) = delete;
  ScopedImporterLog& operator=(const ScopedImporterLog&) = delete;
  ImporterMessages messages;

private:
  bool owned_ = false;
};

std::string importer_report(const std::string& name, const ImporterMessages::Kind& kind, const char* what) {
  return fmt::format("{}: loaded, but the importer reported {} problem{}{}; the first: {}", name, kind.count,
                     kind.count == 1 ? "" : "s", what, kind.first);
}

std::string importer_error(const Assimp::Importer& importer) {
  std::string e = importer.GetErrorString();
  while (!e.empty() && (e.back() == '\n' || e.back() == '\r' || e.back() == ' ')) e.pop_back();
  std::replace(e.begin(), e.end(), '\n', ' ');
  // What the validation step says of a file that holds nothing at all.
  if (e.find("mNumMeshes is 0") != std::string::npos) return "holds no triangles (the importer found no mesh in it)";
  return e.empty() ? "unreadable or unsupported file" : e;
}

// The file system as the importer sees it, with one file (the model) read from memory:
// the rewritten glTF, while its buffers and images still come from disk.
class RewrittenFileSystem : public Assimp::DefaultIOSystem {
public:
  RewrittenFileSystem(std::string file, const std::string& bytes) : file_(std::move(file)), bytes_(bytes) {}
  Assimp::IOStream* Open(const char* file, const char* mode) override {
    if (file && file_ == file)
      return new Assimp::MemoryIOStream(reinterpret_cast<const uint8_t*>(bytes_.data()), bytes_.size(), false);
    return Assimp::DefaultIOSystem::Open(file, mode);
  }

private:
  std::string file_;
  const std::string& bytes_;
};

// Tangents where a material has a normal map and a mesh has none (CalcTangentSpace leaves
// the meshes that have them alone).
const aiScene* add_tangents(Assimp::Importer& importer, const aiScene* scene, const Source& source) {
  if (!source.gltf || !any_normal_map(*scene)) return scene;
  bool missing = false;
  for (unsigned i = 0; i < scene->mNumMeshes; ++i) {
    const aiMesh* m = scene->mMeshes ? scene->mMeshes[i] : nullptr;
    missing = missing || (m && !m->HasTangentsAndBitangents() && m->HasNormals() && m->HasTextureCoords(0));
  }
  if (!missing) return scene;
  const aiScene* out = importer.ApplyPostProcessing(aiProcess_CalcTangentSpace);
  if (!out) throw Error(source.name, importer_error(importer));
  return out;
}

Mesh finish_import(Assimp::Importer& importer, const aiScene* scene, const Source& source,
                   const ImporterMessages& messages) {
  if (!scene) throw Error(source.name, importer_error(importer));
  scene = add_tangents(importer, scene, source);
  Mesh mesh = convert(*scene, source);
  if (messages.geometry.count > 0) warn(importer_report(source.name, messages.geometry, ""));
  if (messages.materials.count > 0)
    mesh.material_warnings.push_back(importer_report(source.name, messages.materials, " with its materials"));
  return mesh;
}

void configure(Assimp::Importer& importer) {
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
}

}  // namespace

Mesh import_mesh_memory(const std::string& bytes, const std::string& format_hint, const std::string& name) {
  Source source{name, is_gltf_extension(format_hint), {}};
  if (source.gltf) source.json = inspect_gltf_json(bytes, lower(format_hint) == "glb");
  const std::string& input = source.json.rewritten.empty() ? bytes : source.json.rewritten;
  ScopedImporterLog log;
  Assimp::Importer importer;
  configure(importer);
  const aiScene* scene = importer.ReadFileFromMemory(input.data(), input.size(), kImportFlags, format_hint.c_str());
  return finish_import(importer, scene, source, log.messages);
}

Mesh import_mesh_file(const std::filesystem::path& file) {
  Source source{file.string(), is_gltf_extension(file.extension().string()), {}};
  if (source.gltf) {
    source.json =
        inspect_gltf_json(read_whole_file(file, "cannot open mesh file"), lower(file.extension().string()) == ".glb");
  }
  ScopedImporterLog log;
  Assimp::Importer importer;
  configure(importer);
  if (!source.json.rewritten.empty())
    importer.SetIOHandler(new RewrittenFileSystem(source.name, source.json.rewritten));
  const aiScene* scene = importer.ReadFile(source.name, kImportFlags);
  return finish_import(importer, scene, source, log.messages);
}

}  // namespace ot
