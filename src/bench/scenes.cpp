#include "bench/scenes.h"

#include <fmt/format.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/error.h"

namespace ot::bench {
namespace {

namespace fs = std::filesystem;

bool holds_scenes(const fs::path& dir) {
  std::error_code ec;
  return fs::is_regular_file(dir / "cornell-bunny.json", ec);
}

fs::path executable_dir() {
  std::error_code ec;
  fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path() : exe.parent_path();
}

const char* thesis_label(const std::string& name) {
  if (name == "bunny") return "1 bunny (simplified)";
  if (name == "deer") return "2 deer";
  if (name == "hubble") return "3 space telescope";
  if (name == "dragon") return "4 Stanford dragon";
  return nullptr;
}

}  // namespace

fs::path find_scene_dir(const fs::path& given) {
  if (!given.empty()) {
    if (!holds_scenes(given)) throw Error(given.string(), "holds no cornell-bunny.json (expected octrace's scenes/)");
    return given;
  }
  if (holds_scenes("scenes")) return fs::absolute("scenes");
  for (fs::path dir = executable_dir(); !dir.empty(); dir = dir.parent_path()) {
    if (holds_scenes(dir / "scenes")) return dir / "scenes";
    if (dir == dir.parent_path()) break;
  }
  throw Error(
      "cannot find the thesis's scenes (scenes/cornell-*.json): run octrace bench from the repository, or pass "
      "--scene-dir DIR");
}

std::vector<std::string> thesis_scene_names() { return {"bunny", "deer", "hubble", "dragon"}; }

BenchScene resolve_scene(const std::string& name, const fs::path& scene_dir) {
  if (const char* label = thesis_label(name)) return {name, label, scene_dir / ("cornell-" + name + ".json")};
  if (name.ends_with(".json")) {
    std::error_code ec;
    if (!fs::is_regular_file(name, ec)) throw Error(name, "cannot open scene file");
    fs::path file(name);
    return {file.stem().string(), file.stem().string(), file};
  }
  throw Error("--scenes",
              fmt::format("unknown scene \"{}\" (expected bunny, deer, hubble, dragon or a .json file)", name));
}

const std::vector<ScalingMesh>& scaling_meshes() {
  static const std::vector<ScalingMesh> meshes = {
      {"dragon-11k", "dragon/dragon_vrip_res4.ply.gz", "dragon", 11102},
      {"dragon-48k", "dragon/dragon_vrip_res3.ply.gz", "dragon", 47794},
      {"dragon-100k", "dragon/dragon_100k.obj", "dragon", 100000},
      {"dragon-203k", "dragon/dragon_vrip_res2.ply.gz", "dragon", 202520},
      {"dragon-871k", "dragon/dragon_vrip.ply.gz", "dragon", 871414},
      {"bunny-1.1M", "bunny/bunny_1114656_loop2.ply", "bunny", 1114656},
  };
  return meshes;
}

fs::path asset_dir(const fs::path& scene_dir) { return (scene_dir / ".." / "assets" / "models").lexically_normal(); }

Scene load_scene_with_model(const fs::path& base, const fs::path& model) {
  std::error_code ec;
  if (!fs::is_regular_file(model, ec)) {
    throw Error(model.string(), "model not found (scripts/get-assets.sh brings and makes the benchmark's models)");
  }
  nlohmann::ordered_json j;
  try {
    j = nlohmann::ordered_json::parse(read_scene_text(base), nullptr, true, true);
  } catch (const nlohmann::json::exception& e) {
    throw Error(base.string(), fmt::format("invalid JSON: {}", e.what()));
  }
  nlohmann::ordered_json* mesh = nullptr;
  if (j.contains("objects") && j["objects"].is_array()) {
    for (auto& o : j["objects"]) {
      if (o.is_object() && o.value("type", "") == "mesh") mesh = &o;
    }
  }
  if (!mesh) throw Error(base.string(), "has no mesh object whose model the scaling series could replace");
  (*mesh)["file"] = fs::absolute(model).string();
  return parse_scene(j.dump(2), base);
}

std::uint64_t model_triangles(const Scene& scene) {
  std::uint64_t n = 0;
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    if (scene.objects[i].kind == Object::Kind::Mesh) n += scene.triangle_count(i);
  }
  return n;
}

}  // namespace ot::bench
