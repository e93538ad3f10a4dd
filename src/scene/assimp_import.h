// The import itself: assimp reads a file (or bytes in memory) and its scene becomes a
// Mesh, checked (index ranges, vertex counts). glTF 2.0 files also get PBR materials,
// their images and the vertex attributes (gltf_material.h, gltf_json.h). Runs in the
// calling process; load_mesh (mesh.h) runs it in a child process.
#pragma once
#include <filesystem>
#include <string>

#include "scene/mesh.h"

namespace ot {

// `file` must exist and be a non-empty regular file (load_mesh_in_process checks).
Mesh import_mesh_file(const std::filesystem::path& file);
// `format_hint`: an extension such as "ply" or "glb"; `name` is what errors name.
Mesh import_mesh_memory(const std::string& bytes, const std::string& format_hint, const std::string& name);

}  // namespace ot
