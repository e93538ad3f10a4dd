// Scene: camera, render settings, materials and objects as the scene file describes them,
// plus the world-space geometry derived from them. Objects keep their own geometry and a
// transform, so an object can be moved after loading (set_transform) and the world
// geometry rebuilt without reloading anything.
#pragma once
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "core/math.h"
#include "core/names.h"
#include "scene/environment.h"
#include "scene/mesh.h"
#include "scene/pbr_desc.h"
#include "shaders/layout.h"

namespace ot {

// The values are the shaders' OT_MAT_* (a material's type goes to the GPU as it is).
enum class MaterialType : std::uint32_t {
  Diffuse = OT_MAT_DIFFUSE,
  Mirror = OT_MAT_MIRROR,
  Glass = OT_MAT_GLASS,
  Pbr = OT_MAT_PBR
};
static_assert(OT_MAT_DIFFUSE == 0u && OT_MAT_MIRROR == 1u && OT_MAT_GLASS == 2u && OT_MAT_PBR == 3u,
              "kMaterialTypeNames is indexed by type");
inline constexpr NameTable<MaterialType, 4> kMaterialTypeNames{{"diffuse", "mirror", "glass", "pbr"}};

// Diffuse, mirror and glass use albedo, emission and ior; a PBR material (glTF 2.0
// metallic-roughness) uses `pbr`, whose texture slots index Scene::images, and keeps
// albedo = its base colour and emission = its emission for what reads only those (light
// power, the albedo AOV).
struct Material {
  std::string name;
  MaterialType type = MaterialType::Diffuse;
  vec3 albedo{0.8f};
  vec3 emission{0.0f};
  float ior = 1.5f;
  PbrDesc pbr;
  bool emissive() const { return emission.x > 0.0f || emission.y > 0.0f || emission.z > 0.0f; }
};

// A pinhole camera, or a thin lens when aperture_radius > 0: in focus at focus_distance
// along the view axis (0: at look_at's distance).
struct Camera {
  vec3 position{0.0f, 0.0f, 1.0f};
  vec3 look_at{0.0f};
  vec3 up{0.0f, 1.0f, 0.0f};
  float fov_y = 39.3f;  // degrees
  float near_clip = 0.0f;
  float aperture_radius = 0.0f;
  float focus_distance = 0.0f;
  float focus() const { return focus_distance > 0.0f ? focus_distance : glm::length(look_at - position); }
};

// The environment light (scene file's "environment"): an equirectangular map, lighting
// the scene and seen by camera rays unless `visible` is false (they then see background).
struct EnvironmentSettings {
  std::filesystem::path file;  // empty: no environment
  float intensity = 1.0f;
  float rotate_deg = 0.0f;
  bool visible = true;
  std::shared_ptr<const EnvironmentMap> map;  // built with intensity and rotate_deg
};

struct RenderSettings {
  int width = 600;
  int height = 600;
  int spp = 1000;
  int max_depth = 8;
  std::uint32_t seed = 0;
  float noise_threshold = 0.0f;  // adaptive sampling (render/adaptive.h); 0: off
  int min_spp = 0;               // 0: derived from the threshold
};

// Scale, then rotate about X, then Y, then Z (degrees), then translate.
struct Transform {
  vec3 scale{1.0f};
  vec3 rotate_deg{0.0f};
  vec3 translate{0.0f};
  mat4 matrix() const;
};

inline constexpr std::uint32_t kNoMaterial = 0xFFFFFFFFu;

struct Object {
  enum class Kind { Sphere, Quad, Mesh };
  Kind kind = Kind::Sphere;
  std::string name;
  std::uint32_t material = kNoMaterial;  // meshes: kNoMaterial keeps the file's materials
  // Sphere and quad as written in the scene file (before `transform`).
  vec3 center{0.0f};
  float radius = 1.0f;
  vec3 origin{0.0f};
  vec3 edge_u{1.0f, 0.0f, 0.0f};
  vec3 edge_v{0.0f, 1.0f, 0.0f};
  // Mesh in object space; its materials were appended to the scene's at mesh_material_base.
  std::shared_ptr<const Mesh> mesh;
  std::uint32_t mesh_material_base = 0;
  std::filesystem::path file;
  Transform transform;
  // The transform mirrors (an odd number of negative scales): triangles are wound the other way.
  bool mirrored() const;
};

// One world-space triangle; `vertex_normals` is false for flat shading.
struct WorldTriangle {
  vec3 p[3];
  vec3 n[3];
  bool vertex_normals = false;
  std::uint32_t material = 0;
  std::uint32_t object = 0;
};

// Which corner of a mesh face is corner k of its world triangle: a mirroring transform
// reverses the winding (Scene::write_world).
inline int mesh_corner(bool mirrored, int k) { return mirrored && k > 0 ? 3 - k : k; }

struct WorldSphere {
  vec3 center;
  float radius;
  std::uint32_t material;
  std::uint32_t object;
};

class Scene {
public:
  std::filesystem::path file;  // the scene file, for messages
  Camera camera;
  RenderSettings render;
  vec3 background{0.0f};
  EnvironmentSettings environment;
  std::vector<Material> materials;
  std::vector<TextureImage> images;  // the PBR materials' textures (TextureSlot::image)
  std::vector<Object> objects;

  // World-space geometry of all objects, in object order.
  const std::vector<WorldTriangle>& triangles() const { return triangles_; }
  const std::vector<WorldSphere>& spheres() const { return spheres_; }
  // Which object each world triangle / sphere belongs to is stored with it; these give the
  // range of an object's triangles.
  std::uint32_t first_triangle(std::size_t object) const { return object_first_triangle_[object]; }
  std::uint32_t triangle_count(std::size_t object) const;

  // Recomputes the world geometry from the objects (call after adding objects).
  void build_world();
  // Moves one object; only its world geometry is recomputed.
  void set_transform(std::size_t object, const Transform& t);
  Aabb bounds() const;

private:
  void append_world(std::size_t object);
  void write_world(std::size_t object, std::uint32_t first_triangle, std::uint32_t first_sphere);
  std::vector<WorldTriangle> triangles_;
  std::vector<WorldSphere> spheres_;
  std::vector<std::uint32_t> object_first_triangle_;
  std::vector<std::uint32_t> object_first_sphere_;
};

// Parses a scene file (JSON, see README); throws ot::Error naming the file, line and field.
Scene load_scene(const std::filesystem::path& file);
// A scene file's text: a regular file of at most kMaxSceneFileBytes; throws ot::Error naming it.
inline constexpr std::uintmax_t kMaxSceneFileBytes = 64u << 20;
std::string read_scene_text(const std::filesystem::path& file);
// The largest sphere radius: beyond it single precision no longer resolves the surface
// near its points (a point is only known to about 1e-7 of the radius).
inline constexpr double kMaxSphereRadius = 1e5;
// The same from text already in memory; `file` names it in messages and anchors relative mesh paths.
Scene parse_scene(const std::string& text, const std::filesystem::path& file);

}  // namespace ot
