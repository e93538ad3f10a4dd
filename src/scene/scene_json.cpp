// The scene file's schema, checked field by field on the document json_reader.h parses
// (the README's "Scene files" shows it as an example). Every error names the file, the
// line and the field path. The fields, their types and ranges (defaults in brackets):
//
//   camera       position, look_at: [x,y,z]; up [0,1,0]; fov_y (0.001..179.9) [39.3];
//                near_clip >= 0 [0]; aperture_radius >= 0 [0: pinhole];
//                focus_distance > 0 [distance to look_at]
//   render       width, height 1..32768 [600]; spp 1..2^24 [1000]; max_depth 0..1024 [8];
//                seed 0..2^32-1 [0]
//   background   [r,g,b] >= 0 [0]
//   environment  file (.hdr/.exr/.pfm/.png, relative to the scene file); intensity >= 0 [1];
//                rotate_deg [0]; visible [true]
//   materials    NAME: type diffuse | mirror | glass | pbr [diffuse]
//     diffuse, mirror, glass: albedo [r,g,b] in [0,1] [0.8; glass 1]; emission >= 0 [0];
//                ior 0.001..100 (glass only) [1.5]
//     pbr        base_color [r,g,b] or [r,g,b,a] in [0,1] [1]; metallic, roughness in [0,1]
//                [1]; ior 1..10 [1.5]; transmission, clearcoat, clearcoat_roughness in
//                [0,1] [0]; emission [r,g,b] >= 0 [0]; emission_strength >= 0 [1];
//                alpha_mode opaque | mask | blend [opaque]; alpha_cutoff in [0,1] [0.5];
//                normal_scale [1]; base_color_texture, metallic_roughness_texture,
//                normal_texture, emission_texture: image files relative to the scene file
//                (stb's formats, .hdr, .exr; HDR and EXR are linear in every slot)
//   objects      sphere: center, radius (0..1e5], material
//                quad: origin, edge_u, edge_v, material
//                mesh: file, material [the file's own], transform {scale (number or
//                [sx,sy,sz], not 0) [1], rotate_deg [0], translate [0]}
#include "scene/json_reader.h"

#include <fmt/format.h>

#include <map>

#include "core/error.h"
#include "core/file.h"
#include "scene/scene.h"

namespace ot {
namespace {

using json_reader::json;
using json_reader::Reader;

// Images loaded for the scene's own materials, by (file, sRGB): each is loaded once.
struct ImageCache {
  std::map<std::pair<std::filesystem::path, bool>, std::int32_t> index;
};

void read_camera(const Reader& r, const json& j, Camera& cam) {
  const std::string p = "camera";
  r.only(j, p, {"position", "look_at", "up", "fov_y", "near_clip", "aperture_radius", "focus_distance"});
  cam.position = r.vector(r.require(j, p, "position"), "camera.position");
  cam.look_at = r.vector(r.require(j, p, "look_at"), "camera.look_at");
  if (const json* up = r.find(j, "up")) cam.up = r.vector(*up, "camera.up");
  if (const json* fov = r.find(j, "fov_y")) cam.fov_y = r.real(*fov, "camera.fov_y", 1e-3, 179.9);
  if (const json* nc = r.find(j, "near_clip")) cam.near_clip = r.real(*nc, "camera.near_clip", 0.0, 1e30);
  if (const json* a = r.find(j, "aperture_radius"))
    cam.aperture_radius = r.real(*a, "camera.aperture_radius", 0.0, 1e30);
  if (const json* f = r.find(j, "focus_distance")) {
    cam.focus_distance = r.real(*f, "camera.focus_distance", 0.0, 1e30);
    if (cam.focus_distance <= 0.0f) r.fail("camera.focus_distance", "must be positive");
  }
  vec3 view = cam.look_at - cam.position;
  if (glm::length(view) == 0.0f) r.fail("camera.look_at", "equals camera.position: the camera looks nowhere");
  // The camera's axes are computed in float (make_frame_params): their squares must not overflow.
  if (!std::isfinite(glm::dot(view, view)))
    r.fail("camera.look_at", "is too far from camera.position (at most about 1e19 apart)");
  if (!std::isfinite(glm::dot(cam.up, cam.up))) r.fail("camera.up", "is too long (at most about 1e19)");
  if (glm::length(glm::cross(glm::normalize(view), cam.up)) < 1e-6f) {
    r.fail("camera.up", "is zero or parallel to the view direction");
  }
}

void read_render(const Reader& r, const json& j, RenderSettings& s) {
  r.only(j, "render", {"width", "height", "spp", "max_depth", "seed", "noise_threshold", "min_spp"});
  if (const json* v = r.find(j, "width")) s.width = static_cast<int>(r.integer(*v, "render.width", 1, 32768));
  if (const json* v = r.find(j, "height")) s.height = static_cast<int>(r.integer(*v, "render.height", 1, 32768));
  if (const json* v = r.find(j, "spp")) s.spp = static_cast<int>(r.integer(*v, "render.spp", 1, 1 << 24));
  if (const json* v = r.find(j, "max_depth"))
    s.max_depth = static_cast<int>(r.integer(*v, "render.max_depth", 0, 1024));
  if (const json* v = r.find(j, "seed"))
    s.seed = static_cast<std::uint32_t>(r.integer(*v, "render.seed", 0, 0xFFFFFFFFll));
  if (const json* v = r.find(j, "noise_threshold")) s.noise_threshold = r.real(*v, "render.noise_threshold", 0.0, 1e30);
  if (const json* v = r.find(j, "min_spp")) s.min_spp = static_cast<int>(r.integer(*v, "render.min_spp", 1, 1 << 24));
}

// An image a "pbr" material names, loaded once per (file, sRGB); errors name the file
// and the field that asked for it.
TextureSlot read_texture_field(const Reader& r, const json& j, const std::string& path, bool srgb, Scene& scene,
                               ImageCache& cache) {
  const std::string& name = r.text(j, path);
  if (name.empty()) r.fail(path, "is empty");
  const std::filesystem::path file = scene.file.parent_path() / name;
  auto [it, added] = cache.index.try_emplace({file, srgb}, static_cast<std::int32_t>(scene.images.size()));
  if (added) {
    try {
      scene.images.push_back(read_texture(file, srgb));
    } catch (const Error& e) {
      throw Error(fmt::format("{} (loaded for {} in {})", e.what(), path, scene.file.string()));
    }
  }
  TextureSlot slot;
  slot.image = it->second;
  return slot;
}

void read_pbr(const Reader& r, const json& j, const std::string& p, Material& m, Scene& scene, ImageCache& cache) {
  r.only(j, p,
         {"type", "base_color", "metallic", "roughness", "ior", "transmission", "clearcoat", "clearcoat_roughness",
          "emission", "emission_strength", "alpha_mode", "alpha_cutoff", "normal_scale", "base_color_texture",
          "metallic_roughness_texture", "normal_texture", "emission_texture"});
  PbrDesc& d = m.pbr;
  if (const json* c = r.find(j, "base_color")) {
    if (c->is_array() && c->size() == 4)
      d.base_color = glm::vec4(r.vector(json::array({(*c)[0], (*c)[1], (*c)[2]}), p + ".base_color", 0.0, 1.0),
                               r.real((*c)[3], p + ".base_color[3]", 0.0, 1.0));
    else
      d.base_color = glm::vec4(r.vector(*c, p + ".base_color", 0.0, 1.0), 1.0f);
  }
  auto unit = [&](const char* key, float& out) {
    if (const json* v = r.find(j, key)) out = r.real(*v, p + "." + key, 0.0, 1.0);
  };
  unit("metallic", d.metallic);
  unit("roughness", d.roughness);
  unit("transmission", d.transmission);
  unit("clearcoat", d.clearcoat);
  unit("clearcoat_roughness", d.clearcoat_roughness);
  unit("alpha_cutoff", d.alpha_cutoff);
  if (const json* v = r.find(j, "ior")) d.ior = r.real(*v, p + ".ior", 1.0, 10.0);
  if (const json* v = r.find(j, "normal_scale")) d.normal_scale = r.real(*v, p + ".normal_scale", -100.0, 100.0);
  vec3 emission(0.0f);
  float strength = 1.0f;
  if (const json* e = r.find(j, "emission")) emission = r.vector(*e, p + ".emission", 0.0, 1e30);
  if (const json* e = r.find(j, "emission_strength")) strength = r.real(*e, p + ".emission_strength", 0.0, 1e30);
  d.emission = emission * strength;
  if (const json* a = r.find(j, "alpha_mode")) {
    const std::string& mode = r.text(*a, p + ".alpha_mode");
    if (mode == "opaque")
      d.alpha_mode = OT_ALPHA_OPAQUE;
    else if (mode == "mask")
      d.alpha_mode = OT_ALPHA_MASK;
    else if (mode == "blend")
      d.alpha_mode = OT_ALPHA_BLEND;
    else
      r.fail(p + ".alpha_mode", fmt::format("unknown alpha mode \"{}\" (expected opaque, mask or blend)", mode));
  }
  auto texture = [&](const char* key, bool srgb, TextureSlot& slot) {
    if (const json* t = r.find(j, key)) slot = read_texture_field(r, *t, p + "." + key, srgb, scene, cache);
  };
  texture("base_color_texture", true, d.base_color_texture);
  texture("metallic_roughness_texture", false, d.metallic_roughness_texture);
  texture("normal_texture", false, d.normal_texture);
  texture("emission_texture", true, d.emission_texture);
  m.albedo = vec3(d.base_color);
  m.emission = d.emission;
  m.ior = d.ior;
}

Material read_material(const Reader& r, const json& j, const std::string& name, Scene& scene, ImageCache& cache) {
  const std::string p = "materials." + name;
  Material m;
  m.name = name;
  if (!j.is_object()) r.fail(p, fmt::format("expected an object, got {}", Reader::describe(j)));
  if (const json* t = r.find(j, "type")) {
    const std::string& type = r.text(*t, p + ".type");
    if (auto known = kMaterialTypeNames.find(type))
      m.type = *known;
    else
      r.fail(p + ".type", fmt::format("unknown material type \"{}\" (expected {})", type, kMaterialTypeNames.list()));
  }
  if (m.type == MaterialType::Pbr) {
    read_pbr(r, j, p, m, scene, cache);
    return m;
  }
  r.only(j, p, {"type", "albedo", "emission", "ior"});
  if (m.type == MaterialType::Glass) m.albedo = vec3(1.0f);
  if (const json* a = r.find(j, "albedo")) m.albedo = r.vector(*a, p + ".albedo", 0.0, 1.0);
  if (const json* e = r.find(j, "emission")) m.emission = r.vector(*e, p + ".emission", 0.0, 1e30);
  if (const json* ior = r.find(j, "ior")) {
    if (m.type != MaterialType::Glass) r.fail(p + ".ior", "only glass has an index of refraction");
    m.ior = r.real(*ior, p + ".ior", 1e-3, 100.0);
  }
  return m;
}

void read_environment(const Reader& r, const json& j, Scene& scene) {
  const std::string p = "environment";
  r.only(j, p, {"file", "intensity", "rotate_deg", "visible"});
  EnvironmentSettings& env = scene.environment;
  const std::string& file = r.text(r.require(j, p, "file"), p + ".file");
  if (file.empty()) r.fail(p + ".file", "is empty");
  env.file = scene.file.parent_path() / file;
  if (const json* v = r.find(j, "intensity")) env.intensity = r.real(*v, p + ".intensity", 0.0, 1e30);
  if (const json* v = r.find(j, "rotate_deg")) env.rotate_deg = r.real(*v, p + ".rotate_deg", -1e6, 1e6);
  if (const json* v = r.find(j, "visible")) {
    if (!v->is_boolean()) r.fail(p + ".visible", fmt::format("expected true or false, got {}", Reader::describe(*v)));
    env.visible = v->get<bool>();
  }
  try {
    env.map = std::make_shared<const EnvironmentMap>(load_environment(env.file, env.intensity, env.rotate_deg));
  } catch (const Error& e) {
    throw Error(fmt::format("{} (loaded for environment.file in {})", e.what(), scene.file.string()));
  }
}

std::uint32_t material_ref(const Reader& r, const json& j, const std::string& path, const Scene& scene,
                           std::size_t named_count) {
  const std::string& name = r.text(j, path);
  for (std::size_t i = 0; i < named_count; ++i) {
    if (scene.materials[i].name == name) return static_cast<std::uint32_t>(i);
  }
  std::vector<std::string> names;
  for (std::size_t i = 0; i < named_count; ++i) names.push_back(scene.materials[i].name);
  r.fail(path, fmt::format("unknown material \"{}\" (defined: {})", name,
                           names.empty() ? "none" : fmt::format("{}", fmt::join(names, ", "))));
}

Transform read_transform(const Reader& r, const json& j, const std::string& p) {
  r.only(j, p, {"scale", "rotate_deg", "translate"});
  Transform t;
  if (const json* s = r.find(j, "scale")) {
    t.scale = s->is_number() ? vec3(r.real(*s, p + ".scale")) : r.vector(*s, p + ".scale");
    if (t.scale.x == 0.0f || t.scale.y == 0.0f || t.scale.z == 0.0f) r.fail(p + ".scale", "must not be zero");
  }
  if (const json* rot = r.find(j, "rotate_deg")) t.rotate_deg = r.vector(*rot, p + ".rotate_deg", -1e6, 1e6);
  if (const json* tr = r.find(j, "translate")) t.translate = r.vector(*tr, p + ".translate");
  return t;
}

// A mesh file's own error keeps its name first and says which object asked for it.
std::shared_ptr<const Mesh> load_object_mesh(const std::filesystem::path& mesh_file, const std::string& p,
                                             const std::filesystem::path& scene_file) {
  try {
    Mesh loaded = load_mesh(mesh_file);
    sort_faces_spatially(loaded);
    return std::make_shared<const Mesh>(std::move(loaded));
  } catch (const Error& e) {
    throw Error(fmt::format("{} (loaded for {} in {})", e.what(), p, scene_file.string()));
  }
}

struct MeshCache {
  struct Entry {
    std::shared_ptr<const Mesh> mesh;
    bool warned = false;           // its material warnings were given
    std::int32_t image_base = -1;  // where its images start in Scene::images, once appended
  };
  std::map<std::filesystem::path, Entry> meshes;
};

// A PBR material's texture slots, moved from the mesh's images to the scene's.
void rebase_slots(PbrDesc& d, std::int32_t base) {
  for (TextureSlot* t : d.slots()) {
    if (t->present()) t->image += base;
  }
}

// The mesh file's materials (and, once per file, its images) appended to the scene's.
void append_mesh_materials(Scene& scene, const Object& o, MeshCache::Entry& entry) {
  const Mesh& mesh = *entry.mesh;
  if (entry.image_base < 0) {
    entry.image_base = static_cast<std::int32_t>(scene.images.size());
    scene.images.insert(scene.images.end(), mesh.images.begin(), mesh.images.end());
  }
  for (const MeshMaterial& mm : mesh.materials) {
    Material m;
    m.name = o.file.filename().string() + ":" + mm.name;
    m.albedo = glm::clamp(mm.diffuse, vec3(0.0f), vec3(1.0f));
    m.emission = glm::max(mm.emission, vec3(0.0f));
    if (mm.pbr) {
      m.type = MaterialType::Pbr;
      m.pbr = mm.desc;
      rebase_slots(m.pbr, entry.image_base);
      m.emission = glm::max(m.pbr.emission, vec3(0.0f));
      m.ior = m.pbr.ior;
    }
    scene.materials.push_back(m);
  }
}

Object read_object(const Reader& r, const json& j, const std::string& p, Scene& scene, std::size_t named,
                   MeshCache& cache, int index) {
  if (!j.is_object()) r.fail(p, fmt::format("expected an object, got {}", Reader::describe(j)));
  Object o;
  const std::string& type = r.text(r.require(j, p, "type"), p + ".type");
  if (type == "sphere") {
    r.only(j, p, {"type", "center", "radius", "material"});
    o.kind = Object::Kind::Sphere;
    o.center = r.vector(r.require(j, p, "center"), p + ".center");
    o.radius = r.real(r.require(j, p, "radius"), p + ".radius", 0.0, 1e30);
    if (o.radius <= 0.0f) r.fail(p + ".radius", "must be positive");
    if (static_cast<double>(o.radius) > kMaxSphereRadius) {
      r.fail(p + ".radius", fmt::format("{} is too large (at most {:g}: single precision does not resolve a bigger "
                                        "sphere's surface; a ground plane is a quad)",
                                        j["radius"].dump(), kMaxSphereRadius));
    }
    o.material = material_ref(r, r.require(j, p, "material"), p + ".material", scene, named);
    o.name = fmt::format("sphere {}", index);
  } else if (type == "quad") {
    r.only(j, p, {"type", "origin", "edge_u", "edge_v", "material"});
    o.kind = Object::Kind::Quad;
    o.origin = r.vector(r.require(j, p, "origin"), p + ".origin");
    o.edge_u = r.vector(r.require(j, p, "edge_u"), p + ".edge_u");
    o.edge_v = r.vector(r.require(j, p, "edge_v"), p + ".edge_v");
    const float area = glm::length(glm::cross(o.edge_u, o.edge_v));
    if (area == 0.0f) {
      r.fail(p + ".edge_v",
             "is zero or parallel to edge_u, or the edges are so short that their area is 0 in "
             "single precision");
    }
    if (!std::isfinite(area)) r.fail(p + ".edge_v", "with edge_u spans an area beyond single precision (about 1e38)");
    o.material = material_ref(r, r.require(j, p, "material"), p + ".material", scene, named);
    o.name = fmt::format("quad {}", index);
  } else if (type == "mesh") {
    r.only(j, p, {"type", "file", "material", "transform"});
    o.kind = Object::Kind::Mesh;
    const std::string& file = r.text(r.require(j, p, "file"), p + ".file");
    if (file.empty()) r.fail(p + ".file", "is empty");
    o.file = scene.file.parent_path() / file;
    if (const json* m = r.find(j, "material")) o.material = material_ref(r, *m, p + ".material", scene, named);
    if (const json* t = r.find(j, "transform")) o.transform = read_transform(r, *t, p + ".transform");
    MeshCache::Entry& entry = cache.meshes[o.file];
    if (!entry.mesh) entry.mesh = load_object_mesh(o.file, p, scene.file);
    const auto& mesh = entry.mesh;
    o.mesh = mesh;
    o.name = o.file.filename().string();
    if (o.material == kNoMaterial) {
      if (!entry.warned) {
        for (const std::string& w : mesh->material_warnings) warn(w);
        entry.warned = true;
      }
      o.mesh_material_base = static_cast<std::uint32_t>(scene.materials.size());
      append_mesh_materials(scene, o, entry);
    }
  } else {
    r.fail(p + ".type", fmt::format("unknown object type \"{}\" (expected sphere, quad or mesh)", type));
  }
  return o;
}

}  // namespace

Scene parse_scene(const std::string& text, const std::filesystem::path& file) {
  const json_reader::Document doc = json_reader::parse_document(text, file.string());
  Reader r(file.string(), doc.lines);
  const json& root = doc.root;
  r.only(root, "", {"camera", "render", "background", "environment", "materials", "objects"});
  Scene scene;
  scene.file = file;
  read_camera(r, r.require(root, "", "camera"), scene.camera);
  if (const json* j = r.find(root, "render")) read_render(r, *j, scene.render);
  if (const json* j = r.find(root, "background")) scene.background = r.vector(*j, "background", 0.0, 1e30);
  if (const json* j = r.find(root, "environment")) read_environment(r, *j, scene);
  if (const json* j = r.find(root, "materials")) {
    if (!j->is_object())
      r.fail("materials", fmt::format("expected an object of named materials, got {}", Reader::describe(*j)));
    ImageCache images;
    for (const auto& [name, value] : j->items())
      scene.materials.push_back(read_material(r, value, name, scene, images));
  }
  const std::size_t named = scene.materials.size();
  if (const json* j = r.find(root, "objects")) {
    if (!j->is_array()) r.fail("objects", fmt::format("expected an array, got {}", Reader::describe(*j)));
    MeshCache cache;
    for (std::size_t i = 0; i < j->size(); ++i) {
      std::string p = fmt::format("objects[{}]", i);
      scene.objects.push_back(read_object(r, (*j)[i], p, scene, named, cache, static_cast<int>(i)));
    }
  }
  scene.build_world();
  return scene;
}

std::string read_scene_text(const std::filesystem::path& file) {
  std::error_code ec;
  const auto status = std::filesystem::status(file, ec);
  if (std::filesystem::is_directory(status)) throw Error(file.string(), "is a directory, not a scene file");
  if (std::filesystem::exists(status) && !std::filesystem::is_regular_file(status))
    throw Error(file.string(), "is not a regular file");
  const std::string too_big =
      fmt::format("a scene file is at most {} MiB (meshes go in files of their own)", kMaxSceneFileBytes >> 20);
  return read_whole_file(file, "cannot open scene file", {kMaxSceneFileBytes, too_big});
}

Scene load_scene(const std::filesystem::path& file) { return parse_scene(read_scene_text(file), file); }

}  // namespace ot
