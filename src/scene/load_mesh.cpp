// Mesh loading through assimp. Gzipped files (.ply.gz) are inflated with zlib first and
// read from memory; everything else is read from disk so that OBJ's MTL files and glTF's
// buffers are found. The result is checked before use: index ranges, vertex counts.
//
// Debian's assimp aborts on some malformed files (assertions are on; see
// tests/load_mesh_test.cpp), and a parser can loop. So load_mesh runs the import in a
// forked child process with a time limit, which sends the mesh back through a pipe: a
// crash or a hang there becomes an ordinary error naming the file.
#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <fmt/format.h>
#include <zlib.h>
#include <assimp/DefaultLogger.hpp>
#include <assimp/LogStream.hpp>

#include <functional>

#include <poll.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <assimp/Importer.hpp>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <string_view>

#include "core/error.h"
#include "core/file.h"
#include "core/sanitizer.h"
#include "scene/mesh.h"

namespace ot {
namespace {

// ValidateDataStructure checks what the reader produced (face indices in range, pointers
// set) before the other steps use it; Debian's assimp does not do that unless asked.
constexpr unsigned kImportFlags =
    aiProcess_ValidateDataStructure | aiProcess_Triangulate | aiProcess_SortByPType | aiProcess_PreTransformVertices;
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

vec3 color(const aiMaterial& m, const char* key, unsigned type, unsigned index, vec3 fallback) {
  aiColor4D c;
  if (m.Get(key, type, index, c) != AI_SUCCESS) return fallback;
  return {c.r, c.g, c.b};
}

// `ply`: the file is PLY, which has no materials; assimp gives it an unnamed white one.
MeshMaterial convert_material(const aiMaterial& m, unsigned index, bool ply) {
  MeshMaterial out;
  aiString name;
  const bool named = m.Get(AI_MATKEY_NAME, name) == AI_SUCCESS && name.length > 0;
  out.name = named ? name.C_Str() : fmt::format("material{}", index);
  // What assimp makes up for a file without materials (its grey differs by format: 0.6
  // for OBJ, white for PLY): the scene format's default diffuse instead.
  if (out.name == AI_DEFAULT_MATERIAL_NAME || (ply && !named)) return {out.name, vec3(0.8f), vec3(0.0f)};
  out.diffuse = color(m, AI_MATKEY_BASE_COLOR, color(m, AI_MATKEY_COLOR_DIFFUSE, vec3(0.8f)));
  out.emission = color(m, AI_MATKEY_COLOR_EMISSIVE, vec3(0.0f));
  float strength = 1.0f;
  if (m.Get(AI_MATKEY_EMISSIVE_INTENSITY, strength) == AI_SUCCESS && std::isfinite(strength)) out.emission *= strength;
  if (!finite(out.diffuse)) out.diffuse = vec3(0.8f);
  if (!finite(out.emission)) out.emission = vec3(0.0f);
  return out;
}

// Triangles with the same three corners in the same cyclic order as an earlier one (a
// reversed copy is a back face, not a repeat); faces of no area (coinciding or collinear
// corners) are left to the degenerate-triangle count.
std::size_t count_repeated_faces(const Mesh& mesh) {
  using Key = std::array<std::uint32_t, 9>;
  std::vector<Key> keys;
  keys.reserve(mesh.faces.size());
  for (const glm::uvec3& f : mesh.faces) {
    std::array<std::array<std::uint32_t, 3>, 3> corner;
    for (int k = 0; k < 3; ++k) {
      for (int c = 0; c < 3; ++c) std::memcpy(&corner[k][c], &mesh.positions[f[k]][c], sizeof(float));
    }
    if (degenerate_triangle(mesh.positions[f[0]], mesh.positions[f[1]], mesh.positions[f[2]])) continue;
    int first = 0;
    for (int k = 1; k < 3; ++k) {
      if (corner[k] < corner[first]) first = k;
    }
    Key key;
    for (int k = 0; k < 3; ++k) {
      for (int c = 0; c < 3; ++c) key[3 * k + c] = corner[(first + k) % 3][c];
    }
    keys.push_back(key);
  }
  std::sort(keys.begin(), keys.end());
  std::size_t repeated = 0;
  for (std::size_t i = 1; i < keys.size(); ++i) repeated += keys[i] == keys[i - 1] ? 1 : 0;
  return repeated;
}

bool is_ply(const std::string& file) {
  const std::string f = lower(file);
  return f.ends_with(".ply") || f.ends_with(".ply.gz");
}

// Whether a material has colour or emission textures, which octrace does not use.
bool has_textures(const aiMaterial& m) {
  return m.GetTextureCount(aiTextureType_BASE_COLOR) + m.GetTextureCount(aiTextureType_DIFFUSE) +
             m.GetTextureCount(aiTextureType_EMISSIVE) + m.GetTextureCount(aiTextureType_EMISSION_COLOR) >
         0;
}

Mesh convert(const aiScene& scene, const std::string& name) {
  Mesh mesh;
  std::size_t textured = 0;
  const bool ply = is_ply(name);
  for (unsigned i = 0; i < scene.mNumMaterials; ++i) {
    if (!scene.mMaterials || !scene.mMaterials[i]) throw Error(name, "the importer returned a broken material");
    mesh.materials.push_back(convert_material(*scene.mMaterials[i], i, ply));
    textured += has_textures(*scene.mMaterials[i]) ? 1 : 0;
  }
  if (textured > 0) {
    mesh.material_warnings.push_back(
        fmt::format("{}: the textures of {} material(s) are not used (octrace has none): colour and emission come "
                    "from the materials' factors",
                    name, textured));
  }
  if (mesh.materials.empty()) mesh.materials.push_back({"default", vec3(0.8f), vec3(0.0f)});
  bool all_normals = scene.mNumMeshes > 0;
  std::size_t vertex_total = 0;
  std::size_t face_total = 0;
  if (scene.mNumMeshes > 0 && !scene.mMeshes) throw Error(name, "the importer returned a broken scene");
  for (unsigned i = 0; i < scene.mNumMeshes; ++i) {
    const aiMesh* m = scene.mMeshes[i];
    // Debian's assimp does not validate its output unless asked to; never trust a pointer.
    if (!m || (m->mNumVertices > 0 && !m->mVertices) || (m->mNumFaces > 0 && !m->mFaces))
      throw Error(name, fmt::format("the importer returned a broken mesh {}", i));
  }
  for (unsigned i = 0; i < scene.mNumMeshes; ++i) {
    all_normals = all_normals && scene.mMeshes[i]->HasNormals();
    vertex_total += scene.mMeshes[i]->mNumVertices;
    face_total += scene.mMeshes[i]->mNumFaces;
  }
  if (vertex_total >= 0xFFFFFFFFu || face_total >= 0xFFFFFFFFu)
    throw Error(name, "more than 4 billion vertices or faces");
  mesh.positions.reserve(vertex_total);
  mesh.faces.reserve(face_total);
  mesh.face_material.reserve(face_total);
  if (all_normals) mesh.normals.reserve(vertex_total);
  for (unsigned i = 0; i < scene.mNumMeshes; ++i) {
    const aiMesh& m = *scene.mMeshes[i];
    if (!(m.mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) continue;
    const auto base = static_cast<std::uint32_t>(mesh.positions.size());
    const std::uint32_t material = m.mMaterialIndex < mesh.materials.size() ? m.mMaterialIndex : 0u;
    for (unsigned v = 0; v < m.mNumVertices; ++v) {
      mesh.positions.emplace_back(m.mVertices[v].x, m.mVertices[v].y, m.mVertices[v].z);
      if (all_normals) mesh.normals.emplace_back(m.mNormals[v].x, m.mNormals[v].y, m.mNormals[v].z);
    }
    for (unsigned f = 0; f < m.mNumFaces; ++f) {
      const aiFace& face = m.mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines carry no surface
      if (!face.mIndices) throw Error(name, fmt::format("face {} of mesh {} has no indices", f, i));
      for (unsigned k = 0; k < 3; ++k) {
        if (face.mIndices[k] >= m.mNumVertices) {
          throw Error(name, fmt::format("face {} of mesh {} refers to vertex {} of {}", f, i, face.mIndices[k],
                                        m.mNumVertices));
        }
      }
      mesh.faces.emplace_back(base + face.mIndices[0], base + face.mIndices[1], base + face.mIndices[2]);
      mesh.face_material.push_back(material);
    }
  }
  if (mesh.faces.empty()) throw Error(name, "holds no triangles");
  if (std::size_t repeated = count_repeated_faces(mesh); repeated > 0) {
    warn(fmt::format("{}: {} triangles repeat an earlier triangle (same corners, same winding); they are kept", name,
                     repeated));
  }
  return mesh;
}

// What assimp logs as warnings and errors while it imports one file. An import that
// succeeds anyway (faces dropped, a missing MTL file, ...) gets a warning saying so. The
// messages about the file's materials (a missing MTL file, an unknown material) are kept
// apart: they matter only to a scene that uses the file's materials.
struct ImporterMessages {
  struct Kind {
    std::size_t count = 0;
    std::string first;
  };
  Kind geometry, materials;
};

bool about_materials(const std::string& message) { return lower(message).find("material") != std::string::npos; }

class MessageStream : public Assimp::LogStream {
public:
  explicit MessageStream(ImporterMessages* out) : out_(out) {}
  void write(const char* message) override {
    // assimp logs this as an error for valid OBJ files whose faces come before any "o" or
    // "g" line; it loses nothing.
    if (std::strstr(message, "No object detected to attach a new mesh instance")) return;
    std::string m = message;
    ImporterMessages::Kind& kind = about_materials(m) ? out_->materials : out_->geometry;
    if (kind.count++ > 0) return;
    // "Warn,  T0: text" / "Error, T0: text"
    if (auto colon = m.find(": "); colon != std::string::npos && colon < 16) m.erase(0, colon + 2);
    std::replace(m.begin(), m.end(), '\n', ' ');
    std::replace(m.begin(), m.end(), '\r', ' ');
    while (!m.empty() && m.back() == ' ') m.pop_back();
    if (m.size() > 200) m = m.substr(0, 197) + "...";
    kind.first = m;
  }

private:
  ImporterMessages* out_;
};

// Installs the collecting logger for one import. assimp's logger is global, which is fine
// where imports run: in load_mesh's child process, or in a single-threaded caller.
class ScopedImporterLog {
public:
  ScopedImporterLog() {
    if (!Assimp::DefaultLogger::isNullLogger()) return;  // the caller's own logger: leave it
    Assimp::DefaultLogger::create("", Assimp::Logger::NORMAL, 0);
    Assimp::DefaultLogger::get()->attachStream(new MessageStream(&messages),
                                               Assimp::Logger::Warn | Assimp::Logger::Err);
    owned_ = true;
  }
  ~ScopedImporterLog() {
    if (owned_) Assimp::DefaultLogger::kill();
  }
  ScopedImporterLog(const ScopedImporterLog&) = delete;
  ScopedImporterLog& operator=(const ScopedImporterLog&) = delete;
  ImporterMessages messages;

private:
  bool owned_ = false;
};

std::string importer_report(const std::string& name, const ImporterMessages::Kind& kind, const char* what) {
  return fmt::format("{}: loaded, but the importer reported {} problem{}{}; the first: {}", name, kind.count,
                     kind.count == 1 ? "" : "s", what, kind.first);
}

Mesh convert_and_report(const aiScene& scene, const std::string& name, const ImporterMessages& messages) {
  Mesh mesh = convert(scene, name);
  if (messages.geometry.count > 0) warn(importer_report(name, messages.geometry, ""));
  if (messages.materials.count > 0)
    mesh.material_warnings.push_back(importer_report(name, messages.materials, " with its materials"));
  return mesh;
}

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

std::string importer_error(const Assimp::Importer& importer) {
  std::string e = importer.GetErrorString();
  while (!e.empty() && (e.back() == '\n' || e.back() == '\r' || e.back() == ' ')) e.pop_back();
  std::replace(e.begin(), e.end(), '\n', ' ');
  // What the validation step says of a file that holds nothing at all.
  if (e.find("mNumMeshes is 0") != std::string::npos) return "holds no triangles (the importer found no mesh in it)";
  return e.empty() ? "unreadable or unsupported file" : e;
}

// The child's answer: 'M' and a mesh, or 'E' and a message.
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
  const std::string& bytes() const { return bytes_; }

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

std::string serialize(const Mesh& m) {
  Writer w;
  w.put('M');
  w.put_vector(m.positions);
  w.put_vector(m.normals);
  w.put_vector(m.faces);
  w.put_vector(m.face_material);
  w.put<std::uint64_t>(m.materials.size());
  for (const MeshMaterial& mm : m.materials) {
    w.put_string(mm.name);
    w.put(mm.diffuse);
    w.put(mm.emission);
  }
  w.put<std::uint64_t>(m.material_warnings.size());
  for (const std::string& warning : m.material_warnings) w.put_string(warning);
  return w.bytes();
}

Mesh deserialize(const std::string& bytes, const std::string& name) {
  Reader r(bytes, name);
  char tag = r.get<char>();
  if (tag == 'E') throw Error(r.get_string());
  if (tag != 'M') throw Error(name, "the mesh importer process sent a malformed answer");
  Mesh m;
  m.positions = r.get_vector<vec3>();
  m.normals = r.get_vector<vec3>();
  m.faces = r.get_vector<glm::uvec3>();
  m.face_material = r.get_vector<std::uint32_t>();
  auto materials = r.get<std::uint64_t>();
  if (materials > 1u << 20) throw Error(name, "the mesh importer process sent a malformed answer");
  for (std::uint64_t i = 0; i < materials; ++i) {
    MeshMaterial mm;
    mm.name = r.get_string();
    mm.diffuse = r.get<vec3>();
    mm.emission = r.get<vec3>();
    m.materials.push_back(mm);
  }
  auto warnings = r.get<std::uint64_t>();
  if (warnings > 16) throw Error(name, "the mesh importer process sent a malformed answer");
  for (std::uint64_t i = 0; i < warnings; ++i) m.material_warnings.push_back(r.get_string());
  return m;
}

void write_all(int fd, const std::string& bytes) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;
    done += static_cast<std::size_t>(n);
  }
}

// The importer believes the size fields of malformed files: a 1 KB GLB made it reserve
// 2.2 GB and spend 13 s before it failed. So the child may grow its address space by a
// budget that follows the file's size (2 GiB, plus 128 bytes per byte of file, 512 for
// gzip), where an allocation beyond it fails (std::bad_alloc -> an error naming the file).
void limit_address_space(std::uintmax_t file_bytes, bool gzipped) {
  if (kAddressSanitizer) return;
  std::ifstream statm("/proc/self/statm");
  std::uintmax_t pages = 0;
  if (!(statm >> pages)) return;
  const std::uintmax_t per_byte = gzipped ? 512 : 128;
  const std::uintmax_t now = pages * static_cast<std::uintmax_t>(::sysconf(_SC_PAGESIZE));
  const std::uintmax_t budget =
      (std::uintmax_t(2) << 30) + std::min<std::uintmax_t>(file_bytes, std::uintmax_t(1) << 40) * per_byte;
  struct rlimit limit {};
  limit.rlim_cur = limit.rlim_max = static_cast<rlim_t>(now + budget);
  ::setrlimit(RLIMIT_AS, &limit);
}

// Runs `load` in a child process (after `child_setup`); returns its mesh or throws its
// error, or an error of our own if it crashed or ran past the time limit.
Mesh load_isolated(const std::string& name, double limit_seconds, const std::function<void()>& child_setup,
                   const std::function<Mesh()>& load) {
  int fds[2];
  if (::pipe(fds) != 0) throw Error(name, std::string("cannot create a pipe: ") + std::strerror(errno));
  std::fflush(nullptr);
  pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    throw Error(name, std::string("cannot start the mesh importer process: ") + std::strerror(errno));
  }
  if (pid == 0) {
    ::close(fds[0]);
    std::string answer;
    std::string message;
    try {
      if (child_setup) child_setup();
      answer = serialize(load());
    } catch (const Error& e) {
      message = e.what();
    } catch (const std::bad_alloc&) {
      message = name + ": out of memory while importing the mesh";
    } catch (const std::exception& e) {
      message = name + ": " + e.what();
    }
    if (!message.empty()) {
      Writer w;
      w.put('E');
      w.put_string(message);
      answer = w.bytes();
    }
    write_all(fds[1], answer);
    ::_exit(0);
  }
  ::close(fds[1]);
  std::string bytes;
  char chunk[1 << 16];
  auto start = std::chrono::steady_clock::now();
  bool timed_out = false;
  while (true) {
    double left = limit_seconds - std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (left <= 0.0) {
      timed_out = true;
      break;
    }
    pollfd p{fds[0], POLLIN, 0};
    int ready = ::poll(&p, 1, static_cast<int>(std::min(left, 1.0) * 1000.0) + 1);
    if (ready < 0 && errno == EINTR) continue;
    if (ready <= 0) continue;
    ssize_t n = ::read(fds[0], chunk, sizeof(chunk));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    bytes.append(chunk, static_cast<std::size_t>(n));
  }
  ::close(fds[0]);
  if (timed_out) ::kill(pid, SIGKILL);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (timed_out)
    throw Error(name, fmt::format("the mesh importer (assimp) did not finish within {:.0f} s", limit_seconds));
  if (WIFSIGNALED(status)) {
    throw Error(name,
                fmt::format("the mesh importer (assimp) crashed on this file ({}); the file is probably malformed",
                            strsignal(WTERMSIG(status))));
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) != 0) {
    throw Error(name,
                fmt::format("the mesh importer process failed on this file (exit status {})", WEXITSTATUS(status)));
  }
  return deserialize(bytes, name);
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
  ScopedImporterLog log;
  Assimp::Importer importer;
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  const aiScene* scene = importer.ReadFileFromMemory(bytes.data(), bytes.size(), kImportFlags, format_hint.c_str());
  if (!scene) throw Error(name, importer_error(importer));
  return convert_and_report(*scene, name, log.messages);
}

Mesh load_mesh(const std::filesystem::path& file) { return load_mesh(file, time_limit(file)); }

Mesh load_mesh(const std::filesystem::path& file, double time_limit_seconds) {
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(file, ec);
  const bool gzipped = lower(file.extension().string()) == ".gz";
  return load_isolated(
      file.string(), time_limit_seconds, [&] { limit_address_space(ec ? 0 : size, gzipped); },
      [&] { return load_mesh_in_process(file); });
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
  ScopedImporterLog log;
  Assimp::Importer importer;
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  const aiScene* scene = importer.ReadFile(name, kImportFlags);
  if (!scene) throw Error(name, importer_error(importer));
  return convert_and_report(*scene, name, log.messages);
}

}  // namespace ot
