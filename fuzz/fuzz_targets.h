// The fuzz targets: what one input of each stands for and what octrace must do with it.
// Shared by the libFuzzer binaries (fuzz/fuzzer.cpp) and by the CTest replay of the kept
// corpora and crashers (tests/fuzz_replay_test.cpp), so both hold octrace to the same
// promise: every input gives a scene or mesh that keeps its invariants, or an ot::Error.
// Nothing else (another exception, a broken invariant, a crash, a hang) is allowed.
// FUZZING.md explains the design.
#pragma once
#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace ot::fuzz {

enum class Target {
  SceneJson,  // parse_scene from memory, then the world, GpuScene, octree and BVH (meshes: load_mesh)
  Gunzip,     // inflate_gzip, octrace's own reader of .ply.gz
  Obj,        // OBJ + MTL through load_mesh_in_process, then the world, GpuScene, octree and BVH
  PlyAscii,
  PlyBinary,
  PlyGzip,
  Gltf,      // .gltf + .bin
  Glb,       //
  LoadMesh,  // any of the six mesh formats through load_mesh, the guarded path (child process)
};

inline constexpr Target kAllTargets[] = {Target::SceneJson, Target::Gunzip,    Target::Obj,
                                         Target::PlyAscii,  Target::PlyBinary, Target::PlyGzip,
                                         Target::Gltf,      Target::Glb,       Target::LoadMesh};
inline constexpr Target kMeshFormats[] = {Target::Obj,     Target::PlyAscii, Target::PlyBinary,
                                          Target::PlyGzip, Target::Gltf,     Target::Glb};

// "scene_json", "gunzip", "obj", "ply_ascii", "ply_binary", "ply_gzip", "gltf", "glb", "load_mesh".
std::string_view target_name(Target t);
bool is_mesh_format(Target t);

// Where the mesh formats' inputs split into the main file and its companion (OBJ: the .mtl,
// glTF: the .bin buffer); inputs without it have no companion.
inline constexpr std::string_view kCompanionSeparator = "\n#octrace-companion\n";

// The files one mesh input stands for, written into a folder: `main` is the file to load.
//   obj         mesh.obj [SEP mesh.mtl]
//   ply_ascii   mesh.ply = "ply\nformat ascii 1.0\n" + input
//   ply_binary  mesh.ply = "ply\nformat binary_little_endian 1.0\n" (first byte even) or
//               "..._big_endian..." (odd) + the input after its first byte
//   ply_gzip    mesh.ply.gz = input
//   gltf        mesh.gltf [SEP mesh.bin]
//   glb         mesh.glb = input
//   load_mesh   the first byte picks one of the six formats above (its value modulo 6, in
//               kMeshFormats order); the rest is an input of that format
struct InputFiles {
  std::string main;
  std::vector<std::pair<std::string, std::string>> files;  // name, contents
};
InputFiles mesh_input_files(Target t, std::string_view input);

// How mesh inputs are loaded: in this process (octrace's conversion code under the
// sanitizers; the importer may abort the process) or through load_mesh's child process,
// which must turn any crash or hang of the importer into an ot::Error.
enum class Loader { InProcess, Guarded };

struct Outcome {
  bool loaded = false;    // a scene or mesh came out and kept its invariants
  std::string error;      // the ot::Error's message, when the input was refused
  std::string violation;  // non-empty: octrace broke its promise on this input (a bug)
};

// Runs one input as target `t` does. Scene inputs may name the mesh files "tri.obj",
// "tetra.ply" and "tetra.ply.gz" (made at start) beside the scene file; they load through
// load_mesh, as in `octrace render`.
Outcome run_input(Target t, std::string_view input, Loader loader);

// The guarded loader's time limit here (load_mesh allows a minute and more per file).
inline constexpr double kGuardedTimeLimit = 10.0;

// A folder of this process for the files inputs stand for; removed at exit.
const std::filesystem::path& workspace();

// Makes every child this process forks die plainly of its signal: without libFuzzer's
// crash handlers or a sanitizer's report and death callback, which a child inherits. The
// product's importer child has none of them; with them, a crash of the importer in the
// child would be reported (and by libFuzzer saved) as a crash of the process under test.
void plain_crash_handling_in_children();

}  // namespace ot::fuzz
