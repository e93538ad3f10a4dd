// load_mesh and its relatives: the checks before an import (the file, a gzip layer, a PLY
// header that ends), the import in a child process (isolated_call.h) with a time and
// address-space limit, and the Mesh sent back from it as bytes. The import itself, assimp's
// scene made into a Mesh, is assimp_import.cpp; glTF materials are gltf_material.cpp.
//
// Debian's assimp aborts on some malformed files (assertions are on; see
// tests/load_mesh_test.cpp), and a parser can loop. So load_mesh runs the import in a
// forked child process with a time limit, which sends the mesh back through a pipe: a
// crash or a hang there becomes an ordinary error naming the file.
#include <fmt/format.h>
#include <zlib.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <limits>
#include <string_view>

#include "core/error.h"
#include "core/file.h"
#include "scene/assimp_import.h"
#include "scene/isolated_call.h"
#include "scene/mesh.h"

namespace ot {
namespace {

constexpr std::size_t kMaxInflated = std::size_t(4) << 30;

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

std::string read_file(const std::filesystem::path& file) { return read_whole_file(file, "cannot open mesh file"); }

}  // namespace

std::string inflate_gzip(const std::string& packed, const std::string& name) {
  if (packed.size() > std::numeric_limits<uInt>::max()) throw Error(name, "gzip file is larger than 4 GiB");
  z_stream zs{};
  if (inflateInit2(&zs, 16 + MAX_WBITS) != Z_OK) throw Error(name, "zlib could not start");
  zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(packed.data()));
  zs.avail_in = static_cast<uInt>(packed.size());
  std::string out;
  char chunk[1 << 16];
  int status = Z_OK;
  while (status != Z_STREAM_END) {
    zs.next_out = reinterpret_cast<Bytef*>(chunk);
    zs.avail_out = sizeof(chunk);
    status = inflate(&zs, Z_NO_FLUSH);
    if (status != Z_OK && status != Z_STREAM_END) {
      inflateEnd(&zs);
      throw Error(name, fmt::format("not a valid gzip file ({})", zs.msg ? zs.msg : "truncated"));
    }
    out.append(chunk, sizeof(chunk) - zs.avail_out);
    if (out.size() > kMaxInflated) {
      inflateEnd(&zs);
      throw Error(name, "inflates to more than 4 GiB");
    }
    if (status == Z_OK && zs.avail_in == 0 && zs.avail_out != 0) {
      inflateEnd(&zs);
      throw Error(name, "gzip data is truncated");
    }
  }
  inflateEnd(&zs);
  return out;
}

namespace {

// Debian's assimp (5.2) loops forever on a PLY file whose header never ends, as in a file
// cut off within its header. So a PLY file must show its end_header line (alone on its
// line, as assimp reads it) within its first MiB before assimp gets it.
constexpr std::size_t kPlyHeaderLimit = std::size_t(1) << 20;

void check_ply_header(std::string_view head, const std::string& name) {
  head = head.substr(0, kPlyHeaderLimit);
  std::size_t pos = 0;
  while (pos < head.size()) {
    std::size_t end = head.find('\n', pos);
    std::string_view line = head.substr(pos, end == std::string_view::npos ? std::string_view::npos : end - pos);
    while (!line.empty() && (line.front() == ' ' || line.front() == '\t')) line.remove_prefix(1);
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ' || line.back() == '\t')) line.remove_suffix(1);
    if (line == "end_header") return;
    if (end == std::string_view::npos) break;
    pos = end + 1;
  }
  throw Error(name, "the PLY header has no end_header line within its first MiB (the file is truncated or not PLY)");
}

std::string read_head(const std::filesystem::path& file, std::size_t limit) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw Error(file.string(), "cannot open mesh file");
  std::string head(limit, '\0');
  in.read(head.data(), static_cast<std::streamsize>(limit));
  head.resize(static_cast<std::size_t>(in.gcount()));
  return head;
}

// The child's answer: the mesh as bytes, every vector with its length first.
class Writer {
public:
  template <class T>
  void put(const T& v) {
    bytes_.append(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  template <class T>
  void put_vector(const std::vector<T>& v) {
    put<std::uint64_t>(v.size());
    bytes_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  void put_string(const std::string& s) {
    put<std::uint64_t>(s.size());
    bytes_ += s;
  }
  void put_bool(bool b) { put<std::uint8_t>(b ? 1 : 0); }
  void reserve(std::size_t n) { bytes_.reserve(n); }
  std::string take() { return std::move(bytes_); }

private:
  std::string bytes_;
};

class Reader {
public:
  Reader(const std::string& bytes, const std::string& name) : bytes_(bytes), name_(name) {}
  template <class T>
  T get() {
    T v;
    take(&v, sizeof(T));
    return v;
  }
  template <class T>
  std::vector<T> get_vector() {
    auto n = get<std::uint64_t>();
    if (n > (bytes_.size() - pos_) / sizeof(T)) fail();
    std::vector<T> v(n);
    take(v.data(), n * sizeof(T));
    return v;
  }
  std::string get_string() {
    auto n = get<std::uint64_t>();
    if (n > bytes_.size() - pos_) fail();
    std::string s = bytes_.substr(pos_, n);
    pos_ += n;
    return s;
  }
  bool get_bool() {
    auto b = get<std::uint8_t>();
    if (b > 1) fail();
    return b == 1;
  }
  // A count of at most `limit`.
  std::uint64_t get_count(std::uint64_t limit) {
    auto n = get<std::uint64_t>();
    if (n > limit) fail();
    return n;
  }
  void expect(bool ok) const {
    if (!ok) fail();
  }
  bool at_end() const { return pos_ == bytes_.size(); }

private:
  void take(void* out, std::size_t n) {
    if (n > bytes_.size() - pos_) fail();
    if (n == 0) return;  // an empty vector's data() may be null, which memcpy must not get
    std::memcpy(out, bytes_.data() + pos_, n);
    pos_ += n;
  }
  [[noreturn]] void fail() const { throw Error(name_, "the mesh importer process sent a malformed answer"); }
  const std::string& bytes_;
  const std::string& name_;
  std::size_t pos_ = 0;
};

// Sanity limits on what the child may send.
constexpr std::uint64_t kMaxMaterials = 1u << 20;
constexpr std::uint64_t kMaxWarnings = 16;
constexpr std::uint64_t kMaxImages = 1u << 16;

void put_slot(Writer& w, const TextureSlot& s) {
  w.put(s.image);
  w.put(s.texcoord);
  w.put(s.offset);
  w.put(s.scale);
  w.put(s.rotation);
}

TextureSlot get_slot(Reader& r, std::size_t images) {
  TextureSlot s;
  s.image = r.get<std::int32_t>();
  s.texcoord = r.get<std::uint32_t>();
  s.offset = r.get<glm::vec2>();
  s.scale = r.get<glm::vec2>();
  s.rotation = r.get<float>();
  r.expect(s.image >= -1 && (s.image < 0 || static_cast<std::size_t>(s.image) < images) && s.texcoord <= 1);
  return s;
}

void put_desc(Writer& w, const PbrDesc& d) {
  w.put(d.base_color);
  for (float f : {d.metallic, d.roughness, d.ior, d.transmission, d.clearcoat, d.clearcoat_roughness}) w.put(f);
  w.put(d.emission);
  w.put(d.normal_scale);
  w.put(d.alpha_mode);
  w.put(d.alpha_cutoff);
  w.put_bool(d.double_sided);
  for (const TextureSlot* s : d.slots()) put_slot(w, *s);
}

PbrDesc get_desc(Reader& r, std::size_t images) {
  PbrDesc d;
  d.base_color = r.get<glm::vec4>();
  for (float* f : {&d.metallic, &d.roughness, &d.ior, &d.transmission, &d.clearcoat, &d.clearcoat_roughness})
    *f = r.get<float>();
  d.emission = r.get<vec3>();
  d.normal_scale = r.get<float>();
  d.alpha_mode = r.get<std::uint32_t>();
  d.alpha_cutoff = r.get<float>();
  d.double_sided = r.get_bool();
  r.expect(d.alpha_mode <= OT_ALPHA_BLEND);
  for (TextureSlot* s : d.slots()) *s = get_slot(r, images);
  return d;
}

void put_image(Writer& w, const TextureImage& image) {
  w.put_string(image.name);
  w.put(image.width);
  w.put(image.height);
  w.put_bool(image.srgb);
  w.put(image.wrap_s);
  w.put(image.wrap_t);
  w.put_vector(image.rgba);
  w.put_vector(image.rgba_float);
}

TextureImage get_image(Reader& r) {
  TextureImage image;
  image.name = r.get_string();
  image.width = r.get<int>();
  image.height = r.get<int>();
  image.srgb = r.get_bool();
  image.wrap_s = r.get<std::uint32_t>();
  image.wrap_t = r.get<std::uint32_t>();
  r.expect(image.width > 0 && image.height > 0 && image.width <= kMaxTextureSize && image.height <= kMaxTextureSize);
  r.expect(image.wrap_s <= OT_WRAP_MIRROR && image.wrap_t <= OT_WRAP_MIRROR);
  image.rgba = r.get_vector<std::uint8_t>();
  image.rgba_float = r.get_vector<float>();
  const std::size_t n = std::size_t(image.width) * std::size_t(image.height) * 4;
  r.expect(image.is_float() ? image.rgba.empty() && image.rgba_float.size() == n && !image.srgb
                            : image.rgba.size() == n);
  return image;
}

// About the bytes of serialize_mesh's answer (a reservation, so that the images, the bulk
// of a textured model, are not copied again while the answer grows).
std::size_t answer_bytes(const Mesh& m) {
  std::size_t n = 4096 + m.positions.size() * (2 * sizeof(vec3) + 2 * sizeof(glm::vec2) + 2 * sizeof(glm::vec4)) +
                  m.faces.size() * (sizeof(glm::uvec3) + 4) + m.materials.size() * (sizeof(PbrDesc) + 256);
  for (const TextureImage& image : m.images)
    n += image.rgba.size() + image.rgba_float.size() * sizeof(float) + image.name.size() + 64;
  return n;
}

// Takes the mesh apart as it goes: each image's texels are freed once written, so the
// child holds its images about once, not twice.
std::string serialize_mesh(Mesh&& m) {
  Writer w;
  w.reserve(answer_bytes(m));
  w.put_vector(m.positions);
  w.put_vector(m.normals);
  for (const auto& t : m.texcoords) w.put_vector(t);
  w.put_vector(m.tangents);
  w.put_vector(m.colors);
  w.put_vector(m.faces);
  w.put_vector(m.face_material);
  w.put<std::uint64_t>(m.images.size());
  for (TextureImage& image : m.images) {
    put_image(w, image);
    std::vector<std::uint8_t>().swap(image.rgba);
    std::vector<float>().swap(image.rgba_float);
  }
  w.put<std::uint64_t>(m.materials.size());
  for (const MeshMaterial& mm : m.materials) {
    w.put_string(mm.name);
    w.put(mm.diffuse);
    w.put(mm.emission);
    w.put_bool(mm.pbr);
    if (mm.pbr) put_desc(w, mm.desc);
  }
  w.put<std::uint64_t>(m.material_warnings.size());
  for (const std::string& warning : m.material_warnings) w.put_string(warning);
  return w.take();
}

// Every per-vertex vector empty or one per position.
void check_vertex_vectors(const Mesh& m, Reader& r) {
  const std::size_t n = m.positions.size();
  auto fits = [n](std::size_t size) { return size == 0 || size == n; };
  r.expect(fits(m.normals.size()) && fits(m.texcoords[0].size()) && fits(m.texcoords[1].size()) &&
           fits(m.tangents.size()) && fits(m.colors.size()));
}

Mesh deserialize_mesh(const std::string& bytes, const std::string& name) {
  Reader r(bytes, name);
  Mesh m;
  m.positions = r.get_vector<vec3>();
  m.normals = r.get_vector<vec3>();
  for (auto& t : m.texcoords) t = r.get_vector<glm::vec2>();
  m.tangents = r.get_vector<glm::vec4>();
  m.colors = r.get_vector<glm::vec4>();
  check_vertex_vectors(m, r);
  m.faces = r.get_vector<glm::uvec3>();
  m.face_material = r.get_vector<std::uint32_t>();
  const auto images = r.get_count(kMaxImages);
  for (std::uint64_t i = 0; i < images; ++i) m.images.push_back(get_image(r));
  const auto materials = r.get_count(kMaxMaterials);
  for (std::uint64_t i = 0; i < materials; ++i) {
    MeshMaterial mm;
    mm.name = r.get_string();
    mm.diffuse = r.get<vec3>();
    mm.emission = r.get<vec3>();
    mm.pbr = r.get_bool();
    if (mm.pbr) mm.desc = get_desc(r, m.images.size());
    m.materials.push_back(std::move(mm));
  }
  const auto warnings = r.get_count(kMaxWarnings);
  for (std::uint64_t i = 0; i < warnings; ++i) m.material_warnings.push_back(r.get_string());
  r.expect(r.at_end());
  return m;
}

bool is_gltf_text(const std::filesystem::path& file) { return lower(file.extension().string()) == ".gltf"; }

// The bytes of the regular files in `file`'s folder other than itself (the first 10000).
std::uintmax_t sibling_bytes(const std::filesystem::path& file) {
  std::error_code ec;
  std::filesystem::path folder = file.parent_path().empty() ? std::filesystem::path(".") : file.parent_path();
  std::filesystem::directory_iterator it(folder, ec), end;
  std::uintmax_t total = 0;
  for (int seen = 0; !ec && it != end && seen < 10000; it.increment(ec), ++seen) {
    if (!it->is_regular_file(ec) || it->path().filename() == file.filename()) continue;
    const std::uintmax_t bytes = it->file_size(ec);
    total += ec ? 0 : std::min<std::uintmax_t>(bytes, std::uintmax_t(1) << 36);
  }
  return total;
}

double time_limit(const std::filesystem::path& file) {
  std::error_code ec;
  auto size = std::filesystem::file_size(file, ec);
  return 60.0 + (ec ? 0.0 : 4.0 * static_cast<double>(size) / 1e6);
}

}  // namespace

Mesh load_mesh_from_memory(const std::string& bytes, const std::string& format_hint, const std::string& name) {
  if (bytes.empty()) throw Error(name, "file is empty");
  if (lower(format_hint) == "ply") check_ply_header(bytes, name);
  return import_mesh_memory(bytes, format_hint, name);
}

Mesh load_mesh(const std::filesystem::path& file) { return load_mesh(file, time_limit(file)); }

Mesh load_mesh(const std::filesystem::path& file, double time_limit_seconds) {
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(file, ec);
  const bool gzipped = lower(file.extension().string()) == ".gz";
  // The importer believes the size fields of malformed files: a 1 KB GLB made it reserve
  // 2.2 GB and spend 13 s before it failed. So the child may grow its address space by a
  // budget that follows the file's size (2 GiB, plus 128 bytes per byte of file, 512 for
  // gzip), where an allocation beyond it fails (std::bad_alloc -> an error naming the file).
  // A .gltf file's images are files beside it: those count as part of it.
  const std::uintmax_t budgeted = (ec ? 0 : size) + (is_gltf_text(file) ? sibling_bytes(file) : 0);
  IsolatedTask task{file.string(), "the mesh importer process", "the mesh importer (assimp)", "importing the mesh",
                    time_limit_seconds};
  std::string answer = run_isolated(
      task, [&] { limit_address_space(budgeted, gzipped ? 512 : 128); },
      [&] { return serialize_mesh(load_mesh_in_process(file)); });
  return deserialize_mesh(answer, task.name);
}

Mesh load_mesh_in_process(const std::filesystem::path& file) {
  const std::string name = file.string();
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) throw Error(name, "mesh file not found");
  if (!std::filesystem::is_regular_file(file, ec)) throw Error(name, "is not a regular file");
  if (std::filesystem::file_size(file, ec) == 0) throw Error(name, "file is empty");
  if (lower(file.extension().string()) == ".gz") {
    std::string inner = lower(file.stem().extension().string());
    if (inner.empty()) throw Error(name, "gzipped file without an inner extension (such as .ply.gz)");
    return load_mesh_from_memory(inflate_gzip(read_file(file), name), inner.substr(1), name);
  }
  if (lower(file.extension().string()) == ".ply") check_ply_header(read_head(file, kPlyHeaderLimit), name);
  return import_mesh_file(file);
}

}  // namespace ot
