// The scene file reader: JSON (comments allowed) parsed through a SAX handler that
// remembers the line of every field, then checked field by field against the format
// in the README. Every error names the file, the line and the field.
#include <fmt/format.h>

#include <fstream>
#include <iterator>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/error.h"
#include "core/file.h"
#include "scene/scene.h"

namespace ot {
namespace {

// ordered_json keeps the file's order of materials and fields.
using json = nlohmann::ordered_json;

// Input iterator over the text that counts the newlines the JSON lexer has consumed.
class LineCountingIterator {
public:
  using iterator_category = std::input_iterator_tag;
  using value_type = char;
  using difference_type = std::ptrdiff_t;
  using pointer = const char*;
  using reference = const char&;

  LineCountingIterator(const char* p, int* line) : p_(p), line_(line) {}
  reference operator*() const { return *p_; }
  LineCountingIterator& operator++() {
    if (*p_ == '\n') ++*line_;
    ++p_;
    return *this;
  }
  LineCountingIterator operator++(int) {
    LineCountingIterator old = *this;
    ++*this;
    return old;
  }
  bool operator==(const LineCountingIterator& other) const { return p_ == other.p_; }

private:
  const char* p_;
  int* line_;
};

// Builds the DOM like nlohmann's own parser, and records "path" -> line for each field
// and array element (paths look like objects[2].material).
class LineTrackingBuilder : public nlohmann::json_sax<json> {
public:
  explicit LineTrackingBuilder(const int* line) : line_(line) {}

  json root;
  std::map<std::string, int> lines;
  std::string error;
  int error_line = 0;

  bool null() override { return place(nullptr); }
  bool boolean(bool v) override { return place(v); }
  bool number_integer(number_integer_t v) override { return place(v); }
  bool number_unsigned(number_unsigned_t v) override { return place(v); }
  bool number_float(number_float_t v, const string_t&) override { return place(v); }
  bool string(string_t& v) override { return place(v); }
  bool binary(binary_t&) override { return fail("binary values are not JSON"); }
  bool start_object(std::size_t) override { return open(json::object()); }
  bool end_object() override { return close(); }
  bool start_array(std::size_t) override { return open(json::array()); }
  bool end_array() override { return close(); }
  bool key(string_t& k) override {
    if (stack_.back()->contains(k)) return fail(fmt::format("{}: field given twice", join(k)));
    key_ = k;
    lines[join(k)] = *line_;
    return true;
  }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception& ex) override {
    std::string what = ex.what();
    if (auto colon = what.find(": "); what.find("parse error") != std::string::npos && colon != std::string::npos) {
      what = what.substr(colon + 2);
    }
    return fail("invalid JSON: " + what);
  }

private:
  std::string join(const std::string& k) const {
    return paths_.empty() || paths_.back().empty() ? k : paths_.back() + "." + k;
  }

  // Places a value in the current container; returns the path it got.
  std::string put(json value, json** slot) {
    if (stack_.empty()) {
      root = std::move(value);
      *slot = &root;
      return "";
    }
    json& parent = *stack_.back();
    if (parent.is_object()) {
      *slot = &(parent[key_] = std::move(value));
      return join(key_);
    }
    std::string path = fmt::format("{}[{}]", paths_.back(), parent.size());
    lines[path] = *line_;
    parent.push_back(std::move(value));
    *slot = &parent.back();
    return path;
  }
  bool place(json value) {
    json* slot = nullptr;
    put(std::move(value), &slot);
    return true;
  }
  bool open(json value) {
    // A scene is a few levels deep; a file of nested brackets would otherwise cost memory
    // quadratic in its depth (every level's path holds its parents').
    if (stack_.size() >= kMaxDepth) return fail(fmt::format("nested more than {} levels deep", kMaxDepth));
    json* slot = nullptr;
    std::string path = put(std::move(value), &slot);
    stack_.push_back(slot);
    paths_.push_back(path);
    return true;
  }
  bool close() {
    stack_.pop_back();
    paths_.pop_back();
    return true;
  }
  bool fail(const std::string& message) {
    error = message;
    error_line = *line_;
    return false;
  }

  static constexpr std::size_t kMaxDepth = 64;
  const int* line_;
  std::vector<json*> stack_;
  std::vector<std::string> paths_;
  std::string key_;
};

// Typed, range-checked access to the parsed document; failures name file, line and field.
class Reader {
public:
  Reader(std::string file, std::map<std::string, int> lines) : file_(std::move(file)), lines_(std::move(lines)) {}

  [[noreturn]] void fail(const std::string& path, const std::string& message) const {
    throw Error(file_, line_of(path), path.empty() ? message : path + ": " + message);
  }

  void only(const json& obj, const std::string& path, std::initializer_list<const char*> allowed) const {
    if (!obj.is_object()) fail(path, fmt::format("expected an object, got {}", describe(obj)));
    for (const auto& [key, value] : obj.items()) {
      bool known = false;
      for (const char* a : allowed) known = known || key == a;
      if (!known) fail(sub(path, key), fmt::format("unknown field (expected one of: {})", fmt::join(allowed, ", ")));
    }
  }

  const json* find(const json& obj, const char* key) const {
    auto it = obj.find(key);
    return it == obj.end() ? nullptr : &*it;
  }
  const json& require(const json& obj, const std::string& path, const char* key) const {
    const json* j = find(obj, key);
    if (!j) fail(path, fmt::format("missing field \"{}\"", key));
    return *j;
  }

  double number(const json& j, const std::string& path, double lo, double hi) const {
    if (!j.is_number()) fail(path, fmt::format("expected a number, got {}", describe(j)));
    double v = j.get<double>();
    if (!std::isfinite(v) || v < lo || v > hi) fail(path, fmt::format("{} is out of range [{}, {}]", j.dump(), lo, hi));
    return v;
  }
  float real(const json& j, const std::string& path, double lo = -1e30, double hi = 1e30) const {
    return static_cast<float>(number(j, path, lo, hi));
  }
  long long integer(const json& j, const std::string& path, long long lo, long long hi) const {
    if (!j.is_number_integer()) fail(path, fmt::format("expected an integer, got {}", describe(j)));
    bool out = j.is_number_unsigned() ? j.get<unsigned long long>() > static_cast<unsigned long long>(hi) ||
                                            static_cast<long long>(j.get<unsigned long long>()) < lo
                                      : j.get<long long>() < lo || j.get<long long>() > hi;
    if (out) {
      fail(path, fmt::format("{} is out of range [{}, {}]", j.dump(), lo, hi));
    }
    return j.get<long long>();
  }
  vec3 vector(const json& j, const std::string& path, double lo = -1e30, double hi = 1e30) const {
    if (!j.is_array() || j.size() != 3) fail(path, fmt::format("expected an array of 3 numbers, got {}", describe(j)));
    return {real(j[0], path + "[0]", lo, hi), real(j[1], path + "[1]", lo, hi), real(j[2], path + "[2]", lo, hi)};
  }
  const std::string& text(const json& j, const std::string& path) const {
    if (!j.is_string()) fail(path, fmt::format("expected a string, got {}", describe(j)));
    return j.get_ref<const std::string&>();
  }

  static std::string sub(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }

  static std::string describe(const json& j) {
    std::string dumped = j.dump();
    if (dumped.size() > 40) dumped = dumped.substr(0, 37) + "...";
    return fmt::format("{} {}", j.type_name(), dumped);
  }

private:
  int line_of(std::string path) const {
    while (true) {
      if (auto it = lines_.find(path); it != lines_.end()) return it->second;
      auto cut = path.find_last_of(".[");
      if (cut == std::string::npos) return 0;
      path.resize(cut);
    }
  }

  std::string file_;
  std::map<std::string, int> lines_;
};

void read_camera(const Reader& r, const json& j, Camera& cam) {
  const std::string p = "camera";
  r.only(j, p, {"position", "look_at", "up", "fov_y", "near_clip"});
  cam.position = r.vector(r.require(j, p, "position"), "camera.position");
  cam.look_at = r.vector(r.require(j, p, "look_at"), "camera.look_at");
  if (const json* up = r.find(j, "up")) cam.up = r.vector(*up, "camera.up");
  if (const json* fov = r.find(j, "fov_y")) cam.fov_y = r.real(*fov, "camera.fov_y", 1e-3, 179.9);
  if (const json* nc = r.find(j, "near_clip")) cam.near_clip = r.real(*nc, "camera.near_clip", 0.0, 1e30);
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

Material read_material(const Reader& r, const json& j, const std::string& name) {
  const std::string p = "materials." + name;
  r.only(j, p, {"type", "albedo", "emission", "ior"});
  Material m;
  m.name = name;
  if (const json* t = r.find(j, "type")) {
    const std::string& type = r.text(*t, p + ".type");
    if (auto known = kMaterialTypeNames.find(type))
      m.type = *known;
    else
      r.fail(p + ".type", fmt::format("unknown material type \"{}\" (expected {})", type, kMaterialTypeNames.list()));
  }
  if (m.type == MaterialType::Glass) m.albedo = vec3(1.0f);
  if (const json* a = r.find(j, "albedo")) m.albedo = r.vector(*a, p + ".albedo", 0.0, 1.0);
  if (const json* e = r.find(j, "emission")) m.emission = r.vector(*e, p + ".emission", 0.0, 1e30);
  if (const json* ior = r.find(j, "ior")) {
    if (m.type != MaterialType::Glass) r.fail(p + ".ior", "only glass has an index of refraction");
    m.ior = r.real(*ior, p + ".ior", 1e-3, 100.0);
  }
  return m;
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
    bool warned = false;  // its material warnings were given
  };
  std::map<std::filesystem::path, Entry> meshes;
};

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
      for (const MeshMaterial& mm : mesh->materials) {
        Material m;
        m.name = o.file.filename().string() + ":" + mm.name;
        m.albedo = glm::clamp(mm.diffuse, vec3(0.0f), vec3(1.0f));
        m.emission = glm::max(mm.emission, vec3(0.0f));
        scene.materials.push_back(m);
      }
    }
  } else {
    r.fail(p + ".type", fmt::format("unknown object type \"{}\" (expected sphere, quad or mesh)", type));
  }
  return o;
}

}  // namespace

Scene parse_scene(const std::string& text, const std::filesystem::path& file) {
  int line = 1;
  LineTrackingBuilder builder(&line);
  const char* begin = text.data();
  json::sax_parse(LineCountingIterator(begin, &line), LineCountingIterator(begin + text.size(), &line), &builder,
                  json::input_format_t::json, true, true);
  if (!builder.error.empty()) throw Error(file.string(), builder.error_line, builder.error);

  Reader r(file.string(), builder.lines);
  const json& root = builder.root;
  r.only(root, "", {"camera", "render", "background", "materials", "objects"});
  Scene scene;
  scene.file = file;
  read_camera(r, r.require(root, "", "camera"), scene.camera);
  if (const json* j = r.find(root, "render")) read_render(r, *j, scene.render);
  if (const json* j = r.find(root, "background")) scene.background = r.vector(*j, "background", 0.0, 1e30);
  if (const json* j = r.find(root, "materials")) {
    if (!j->is_object())
      r.fail("materials", fmt::format("expected an object of named materials, got {}", Reader::describe(*j)));
    for (const auto& [name, value] : j->items()) scene.materials.push_back(read_material(r, value, name));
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
