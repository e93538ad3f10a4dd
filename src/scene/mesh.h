// Mesh: triangles in object space as a loader produced them, with the file's materials.
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/math.h"
#include "image/texture.h"
#include "scene/pbr_desc.h"

namespace ot {

// A file's material: diffuse and emission for the formats without PBR (OBJ, PLY, ...);
// `pbr` set and `desc` filled for glTF 2.0's metallic-roughness materials (and any other
// format assimp gives PBR factors or textures for), whose slots index Mesh::images.
struct MeshMaterial {
  std::string name;
  vec3 diffuse{0.8f};
  vec3 emission{0.0f};
  bool pbr = false;
  PbrDesc desc;
};

struct Mesh {
  std::vector<vec3> positions;
  std::vector<vec3> normals;  // empty, or one per position
  // Vertex attributes, each empty or one per position: TEXCOORD_0 and TEXCOORD_1 (glTF's
  // convention, (0, 0) the image's top-left), tangents (xyz, w = +-1 the bitangent's sign:
  // b = cross(n, t) w; from the file, else generated where a material has a normal map),
  // and COLOR_0 (linear RGBA; RGB colours get alpha 1). Filled for glTF files only. A
  // vector is empty when no submesh has the attribute; when some do, the vertices of the
  // others get defaults: uv (0, 0), colour (1, 1, 1, 1) (glTF's "no COLOR_0"), tangent
  // (0, 0, 0, 0) (none: the shader makes one), which is also the tangent of a vertex whose
  // generated tangent is degenerate.
  std::vector<glm::vec2> texcoords[2];
  std::vector<glm::vec4> tangents;
  std::vector<glm::vec4> colors;
  std::vector<glm::uvec3> faces;
  std::vector<std::uint32_t> face_material;  // index into materials, one per face
  std::vector<MeshMaterial> materials;       // at least one
  std::vector<TextureImage> images;          // decoded, as the materials' TextureSlots use them
  // Problems with the file's materials (a missing MTL file, unused textures): warnings for
  // a scene that uses them, and nothing to one that gives the mesh a material of its own.
  std::vector<std::string> material_warnings;
};

// Loads OBJ (+MTL), PLY (ASCII, binary, gzipped), glTF 2.0 (.gltf/.glb) and the other
// formats assimp reads. Throws ot::Error naming the file on any failure. Faces whose
// indices are out of range are an error; faces that are not triangles are triangulated.
// The import runs in a child process, so that a crash or hang of the importer on a
// malformed file is an error too.
Mesh load_mesh(const std::filesystem::path& file);
// The same with the child's time limit given (load_mesh allows 60 s + 4 s per MB).
Mesh load_mesh(const std::filesystem::path& file, double time_limit_seconds);
// The same without the child process (for the fuzzers, which must see the importer's crashes).
Mesh load_mesh_in_process(const std::filesystem::path& file);
// Reorders the faces by the Z-order of their centroids (locality for the traversals).
void sort_faces_spatially(Mesh& mesh);
// From bytes in memory, in this process; `format_hint` is a file extension such as "ply".
Mesh load_mesh_from_memory(const std::string& bytes, const std::string& format_hint, const std::string& name);
// Inflates gzip data (one member; at most 4 GiB); throws ot::Error naming `name` if it is
// not gzip, is damaged or is truncated.
std::string inflate_gzip(const std::string& packed, const std::string& name);

}  // namespace ot
