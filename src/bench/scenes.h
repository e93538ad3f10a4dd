// The benchmark's scenes: the thesis's four Cornell boxes (scenes/cornell-*.json), and the
// scaling series — the same box holding the dragon at five resolutions and a
// 1.1-million-triangle bunny — made from those scene files with only the model replaced.
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "scene/scene.h"

namespace ot::bench {

struct BenchScene {
  std::string name;   // "bunny", or the file's stem for other scene files
  std::string label;  // the thesis's row label
  std::filesystem::path file;
};

// The folder holding cornell-bunny.json: `given` if not empty, else ./scenes, else
// scenes/ in a folder above the executable. Throws ot::Error when none holds it.
std::filesystem::path find_scene_dir(const std::filesystem::path& given);

// "bunny", "deer", "hubble", "dragon", or a path to any scene file. Throws on others.
BenchScene resolve_scene(const std::string& name_or_file, const std::filesystem::path& scene_dir);
std::vector<std::string> thesis_scene_names();

struct ScalingMesh {
  std::string name;                 // "dragon-11k"
  std::filesystem::path model;      // relative to assets/models
  std::string base_scene;           // the thesis scene whose box, camera and transform it uses
  std::uint64_t nominal_triangles;  // as the model's README counts them
};
const std::vector<ScalingMesh>& scaling_meshes();
std::filesystem::path asset_dir(const std::filesystem::path& scene_dir);  // scene_dir/../assets/models

// Loads `base`, with its last mesh object's file replaced by `model`. Throws ot::Error.
Scene load_scene_with_model(const std::filesystem::path& base, const std::filesystem::path& model);

// Triangles of the scene's mesh objects (the model, not the box's quads).
std::uint64_t model_triangles(const Scene& scene);

}  // namespace ot::bench
