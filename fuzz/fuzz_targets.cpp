#include "fuzz_targets.h"

#include <fmt/format.h>
#include <pthread.h>
#include <unistd.h>
#include <zlib.h>

#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>

#include "accel/accel.h"
#include "core/error.h"
#include "scene/gpu_scene.h"
#include "scene/mesh.h"
#include "scene/scene.h"

// Part of the sanitizers' interface; absent (null) in a build without them.
extern "C" __attribute__((weak)) void __sanitizer_set_death_callback(void (*callback)());

namespace ot::fuzz {
namespace {

// The mesh files scene inputs may refer to: two triangles with an MTL (one material
// emits), a tetrahedron as ASCII PLY, and the same gzipped.
constexpr std::string_view kTriObj =
    "mtllib tri.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvn 0 0 1\n"
    "usemtl glow\nf 1//1 2//1 3//1\nusemtl plain\nf 2//1 4//1 3//1\n";
constexpr std::string_view kTriMtl = "newmtl glow\nKd 0.5 0.5 0.5\nKe 4 4 4\nnewmtl plain\nKd 0.7 0.2 0.2\n";
constexpr std::string_view kTetraPly =
    "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
    "element face 4\nproperty list uchar int vertex_indices\nend_header\n"
    "0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";

// Every name a mesh input can write; removed before each input so none outlives its own.
constexpr const char* kMeshFileNames[] = {"mesh.obj",  "mesh.mtl", "mesh.ply", "mesh.ply.gz",
                                          "mesh.gltf", "mesh.bin", "mesh.glb"};

// Scenes above this many primitives skip the accelerator builds (time per input).
constexpr std::uint32_t kMaxAccelPrims = 20000;

void reset_crash_handling() {
  if (__sanitizer_set_death_callback) __sanitizer_set_death_callback(nullptr);
  for (int s : {SIGABRT, SIGSEGV, SIGBUS, SIGFPE, SIGILL}) std::signal(s, SIG_DFL);
}

[[noreturn]] void harness_failure(const std::string& what) {
  std::fprintf(stderr, "octrace fuzz harness: %s\n", what.c_str());
  std::abort();
}

void write_file(const std::filesystem::path& file, std::string_view contents) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(contents.data(), static_cast<std::streamsize>(contents.size()));
  if (!out) harness_failure("cannot write " + file.string());
}

std::string gzip(std::string_view raw) {
  z_stream zs{};
  if (deflateInit2(&zs, Z_BEST_COMPRESSION, Z_DEFLATED, 16 + MAX_WBITS, 8, Z_DEFAULT_STRATEGY) != Z_OK)
    harness_failure("deflateInit2 failed");
  std::string out(deflateBound(&zs, static_cast<uLong>(raw.size())), '\0');
  zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(raw.data()));
  zs.avail_in = static_cast<uInt>(raw.size());
  zs.next_out = reinterpret_cast<Bytef*>(out.data());
  zs.avail_out = static_cast<uInt>(out.size());
  if (deflate(&zs, Z_FINISH) != Z_STREAM_END) harness_failure("deflate failed");
  out.resize(zs.total_out);
  deflateEnd(&zs);
  return out;
}

class Workspace {
public:
  Workspace() {
    dir_ = std::filesystem::temp_directory_path() / fmt::format("octrace-fuzz-{}", ::getpid());
    std::error_code ec;
    std::filesystem::create_directories(dir_, ec);
    if (ec) harness_failure("cannot create " + dir_.string() + ": " + ec.message());
    write_file(dir_ / "tri.obj", kTriObj);
    write_file(dir_ / "tri.mtl", kTriMtl);
    write_file(dir_ / "tetra.ply", kTetraPly);
    write_file(dir_ / "tetra.ply.gz", gzip(kTetraPly));
  }
  ~Workspace() {
    // Only the process that made it removes it (load_mesh's children exit without this).
    if (owner_ == ::getpid()) {
      std::error_code ec;
      std::filesystem::remove_all(dir_, ec);
    }
  }
  Workspace(const Workspace&) = delete;
  Workspace& operator=(const Workspace&) = delete;
  const std::filesystem::path& dir() const { return dir_; }

private:
  std::filesystem::path dir_;
  pid_t owner_ = ::getpid();
};

// A glTF material's factors are finite and its textures refer to images the mesh has.
std::string check_pbr(const MeshMaterial& mm, std::size_t images) {
  if (!mm.pbr) return "";
  const PbrDesc& d = mm.desc;
  for (float f : {d.base_color.x, d.base_color.y, d.base_color.z, d.base_color.w, d.metallic, d.roughness, d.ior,
                  d.transmission, d.clearcoat, d.clearcoat_roughness, d.normal_scale, d.alpha_cutoff}) {
    if (!std::isfinite(f)) return "PBR material with a non-finite factor";
  }
  if (!finite(d.emission)) return "PBR material with a non-finite emission";
  if (d.alpha_mode > OT_ALPHA_BLEND) return fmt::format("PBR material with alpha mode {}", d.alpha_mode);
  for (const TextureSlot* t : {&d.base_color_texture, &d.metallic_roughness_texture, &d.normal_texture,
                               &d.emission_texture, &d.clearcoat_normal_texture}) {
    if (t->image < -1 || (t->image >= 0 && static_cast<std::size_t>(t->image) >= images))
      return fmt::format("texture slot refers to image {} of {}", t->image, images);
    if (t->texcoord > 1) return fmt::format("texture slot reads TEXCOORD_{}", t->texcoord);
  }
  return "";
}

// Vertex attributes empty or one per position; images of the size they say.
std::string check_attributes_and_images(const Mesh& m) {
  const std::size_t n = m.positions.size();
  for (std::size_t size : {m.texcoords[0].size(), m.texcoords[1].size(), m.tangents.size(), m.colors.size()}) {
    if (size != 0 && size != n) return fmt::format("a vertex attribute of {} values for {} positions", size, n);
  }
  for (const TextureImage& image : m.images) {
    if (image.width <= 0 || image.height <= 0 || image.width > kMaxTextureSize || image.height > kMaxTextureSize)
      return fmt::format("image {} of {}x{} texels", image.name, image.width, image.height);
    const std::size_t texels = std::size_t(image.width) * std::size_t(image.height) * 4;
    if (image.is_float() ? !image.rgba.empty() || image.rgba_float.size() != texels : image.rgba.size() != texels)
      return fmt::format("image {} holds {} bytes and {} floats", image.name, image.rgba.size(),
                         image.rgba_float.size());
  }
  return "";
}

// What every loaded mesh must satisfy before octrace uses it.
std::string check_mesh(const Mesh& m) {
  if (m.materials.empty()) return "mesh without materials";
  if (m.faces.empty()) return "mesh loaded without faces";
  if (m.face_material.size() != m.faces.size())
    return fmt::format("{} face materials for {} faces", m.face_material.size(), m.faces.size());
  if (!m.normals.empty() && m.normals.size() != m.positions.size())
    return fmt::format("{} normals for {} positions", m.normals.size(), m.positions.size());
  for (std::size_t f = 0; f < m.faces.size(); ++f) {
    for (int k = 0; k < 3; ++k) {
      if (m.faces[f][k] >= m.positions.size())
        return fmt::format("face {} refers to vertex {} of {}", f, m.faces[f][k], m.positions.size());
    }
    if (m.face_material[f] >= m.materials.size())
      return fmt::format("face {} has material {} of {}", f, m.face_material[f], m.materials.size());
  }
  for (const MeshMaterial& mm : m.materials) {
    if (!finite(mm.diffuse) || !finite(mm.emission)) return "material with a non-finite colour";
    if (std::string v = check_pbr(mm, m.images.size()); !v.empty()) return v;
  }
  return check_attributes_and_images(m);
}

// A scene holding the mesh as parse_scene makes a mesh object without a "material".
Scene scene_of_mesh(Mesh mesh, const std::filesystem::path& file) {
  sort_faces_spatially(mesh);
  Scene scene;
  scene.file = workspace() / "mesh-scene.json";
  Object o;
  o.kind = Object::Kind::Mesh;
  o.file = file;
  o.name = file.filename().string();
  o.mesh_material_base = 0;
  for (const MeshMaterial& mm : mesh.materials) {
    Material m;
    m.name = o.name + ":" + mm.name;
    m.albedo = glm::clamp(mm.diffuse, vec3(0.0f), vec3(1.0f));
    m.emission = glm::max(mm.emission, vec3(0.0f));
    scene.materials.push_back(m);
  }
  o.mesh = std::make_shared<const Mesh>(std::move(mesh));
  scene.objects.push_back(std::move(o));
  scene.build_world();
  return scene;
}

std::string check_accel(const Accel& a, const GpuScene& gpu) {
  for (std::uint32_t p : a.prim_indices) {
    if (p >= gpu.prim_count())
      return fmt::format("{} refers to primitive {} of {}", accel_name(a.kind), p, gpu.prim_count());
  }
  return "";
}

// What octrace does with a scene before rendering it, on the CPU, with its invariants.
std::string check_scene(const Scene& scene) {
  GpuScene gpu = build_gpu_scene(scene);
  if (gpu.triangles.size() != scene.triangles().size() || gpu.spheres.size() != scene.spheres().size())
    return "GpuScene and Scene disagree on the primitive count";
  for (const gpu::Triangle& t : gpu.triangles) {
    if (t.material >= gpu.materials.size())
      return fmt::format("triangle material {} of {}", t.material, gpu.materials.size());
  }
  for (const gpu::Sphere& s : gpu.spheres) {
    if (s.material >= gpu.materials.size())
      return fmt::format("sphere material {} of {}", s.material, gpu.materials.size());
    if (!(s.radius > 0.0f)) return "sphere with a radius that is not positive";
  }
  float previous = 0.0f;
  for (const gpu::Light& l : gpu.lights) {
    if (l.prim >= gpu.prim_count()) return fmt::format("light on primitive {} of {}", l.prim, gpu.prim_count());
    if (!(l.cdf >= previous && l.cdf <= 1.0f)) return fmt::format("light CDF {} after {}", l.cdf, previous);
    previous = l.cdf;
  }
  if (gpu.prim_count() <= kMaxAccelPrims) {
    AccelParams params;
    params.octree.threads = 1;
    params.bvh.threads = 1;
    if (std::string v = check_accel(build_octree(gpu, params.octree), gpu); !v.empty()) return v;
    if (std::string v = check_accel(build_bvh(gpu, params.bvh), gpu); !v.empty()) return v;
  }
  const RenderSettings& r = scene.render;
  gpu::FrameParams p = make_frame_params(scene, gpu, r.width, r.height, r.max_depth, r.seed);
  if (!finite(p.cam_position) || !finite(p.cam_forward) || !finite(p.cam_right) || !finite(p.cam_up))
    return "camera with non-finite axes";
  if (glm::length(p.cam_right) == 0.0f || glm::length(p.cam_up) == 0.0f) return "camera with a zero axis";
  return "";
}

Outcome run_mesh(Target format, std::string_view input, Loader loader) {
  const std::filesystem::path& dir = workspace();
  std::error_code ec;
  for (const char* name : kMeshFileNames) std::filesystem::remove(dir / name, ec);
  InputFiles files = mesh_input_files(format, input);
  for (const auto& [name, contents] : files.files) write_file(dir / name, contents);
  const std::filesystem::path file = dir / files.main;
  Outcome out;
  Mesh mesh = loader == Loader::InProcess ? load_mesh_in_process(file) : load_mesh(file, kGuardedTimeLimit);
  out.violation = check_mesh(mesh);
  if (out.violation.empty()) out.violation = check_scene(scene_of_mesh(std::move(mesh), file));
  out.loaded = out.violation.empty();
  return out;
}

Outcome run_unchecked(Target t, std::string_view input, Loader loader) {
  if (t == Target::SceneJson) {
    Outcome out;
    Scene scene = parse_scene(std::string(input), workspace() / "scene.json");
    out.violation = check_scene(scene);
    out.loaded = out.violation.empty();
    return out;
  }
  if (t == Target::Gunzip) {
    Outcome out;
    inflate_gzip(std::string(input), "input.gz");
    out.loaded = true;
    return out;
  }
  if (t == Target::LoadMesh) {
    if (input.empty()) throw Error("input", "empty");  // no format byte: nothing to load
    Target format = kMeshFormats[static_cast<unsigned char>(input[0]) % std::size(kMeshFormats)];
    return run_mesh(format, input.substr(1), Loader::Guarded);
  }
  return run_mesh(t, input, loader);
}

}  // namespace

std::string_view target_name(Target t) {
  switch (t) {
    case Target::SceneJson:
      return "scene_json";
    case Target::Gunzip:
      return "gunzip";
    case Target::Obj:
      return "obj";
    case Target::PlyAscii:
      return "ply_ascii";
    case Target::PlyBinary:
      return "ply_binary";
    case Target::PlyGzip:
      return "ply_gzip";
    case Target::Gltf:
      return "gltf";
    case Target::Glb:
      return "glb";
    case Target::LoadMesh:
      return "load_mesh";
  }
  return "unknown";
}

bool is_mesh_format(Target t) {
  for (Target f : kMeshFormats) {
    if (f == t) return true;
  }
  return false;
}

InputFiles mesh_input_files(Target t, std::string_view input) {
  auto split = [&](const char* main, const char* companion) {
    InputFiles f{main, {}};
    std::size_t at = input.find(kCompanionSeparator);
    f.files.emplace_back(main, std::string(input.substr(0, at)));
    if (at != std::string_view::npos)
      f.files.emplace_back(companion, std::string(input.substr(at + kCompanionSeparator.size())));
    return f;
  };
  switch (t) {
    case Target::Obj:
      return split("mesh.obj", "mesh.mtl");
    case Target::Gltf:
      return split("mesh.gltf", "mesh.bin");
    case Target::PlyAscii:
      return {"mesh.ply", {{"mesh.ply", "ply\nformat ascii 1.0\n" + std::string(input)}}};
    case Target::PlyBinary: {
      bool big = !input.empty() && (static_cast<unsigned char>(input[0]) & 1u);
      std::string header = big ? "ply\nformat binary_big_endian 1.0\n" : "ply\nformat binary_little_endian 1.0\n";
      return {"mesh.ply", {{"mesh.ply", header + std::string(input.empty() ? input : input.substr(1))}}};
    }
    case Target::PlyGzip:
      return {"mesh.ply.gz", {{"mesh.ply.gz", std::string(input)}}};
    case Target::Glb:
      return {"mesh.glb", {{"mesh.glb", std::string(input)}}};
    case Target::LoadMesh:
      if (input.empty()) return {"mesh.obj", {{"mesh.obj", ""}}};
      return mesh_input_files(kMeshFormats[static_cast<unsigned char>(input[0]) % std::size(kMeshFormats)],
                              input.substr(1));
    case Target::SceneJson:
    case Target::Gunzip:
      break;
  }
  harness_failure(fmt::format("{} inputs are not mesh files", target_name(t)));
}

Outcome run_input(Target t, std::string_view input, Loader loader) {
  try {
    return run_unchecked(t, input, loader);
  } catch (const Error& e) {
    Outcome out;
    out.error = e.what();
    if (out.error.empty() || out.error.find('\n') != std::string::npos)
      out.violation = "an error message that is not one line: \"" + out.error + "\"";
    return out;
  } catch (const std::exception& e) {
    Outcome out;
    out.violation = fmt::format("an exception other than ot::Error: {}", e.what());
    return out;
  }
}

void plain_crash_handling_in_children() {
  static bool installed = false;
  if (!installed) pthread_atfork(nullptr, nullptr, reset_crash_handling);
  installed = true;
}

const std::filesystem::path& workspace() {
  static Workspace w;
  return w.dir();
}

}  // namespace ot::fuzz
