#include "render/checkpoint.h"

#include <fmt/format.h>

#include <cstring>
#include <fstream>
#include <map>
#include <set>
#include <span>

#include "core/atomic_file.h"
#include "core/error.h"
#include "scene/scene.h"

namespace ot {
namespace {

// Version 02 follows the header with seed_count - 1 more seeds; 01 (one seed) is still read.
constexpr char kMagic[8] = {'O', 'T', 'C', 'K', 'P', 'T', '0', '2'};
constexpr char kMagicOne[8] = {'O', 'T', 'C', 'K', 'P', 'T', '0', '1'};
constexpr std::uint32_t kMaxSeeds = 1u << 20;

struct Header {
  char magic[8];
  std::uint32_t width, height, spp, max_depth, seed, seed_count;  // seed: the first
  std::uint64_t scene_hash, rays, rays_hit, bad_samples;
  double seconds;
};

std::uint64_t fnv1a(const void* data, std::size_t n, std::uint64_t h = 1469598103934665603ull) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ull;
  return h;
}

}  // namespace

std::uint64_t hash_text(const std::string& text) { return fnv1a(text.data(), text.size()); }

std::uint64_t hash_scene(const std::string& text, const Scene& scene) {
  std::uint64_t h = hash_text(text);
  const auto bytes = [&h](const auto& v) { h = fnv1a(v.data(), v.size() * sizeof(v[0]), h); };
  std::set<const Mesh*> hashed;  // a mesh file loaded once for many objects is hashed once
  for (const Object& o : scene.objects) {
    if (!o.mesh || !hashed.insert(o.mesh.get()).second) continue;
    bytes(o.mesh->positions);
    bytes(o.mesh->normals);
    bytes(o.mesh->faces);
    bytes(o.mesh->face_material);
    for (const MeshMaterial& m : o.mesh->materials) {
      h = fnv1a(&m.diffuse, sizeof(m.diffuse), h);
      h = fnv1a(&m.emission, sizeof(m.emission), h);
    }
  }
  return h;
}

Image Checkpoint::image() const {
  Image img(static_cast<int>(width), static_cast<int>(height));
  for (std::size_t i = 0; i < accum.size(); ++i)
    img.pixels[i] = accum[i].w > 0.0f ? vec3(accum[i]) / accum[i].w : vec3(0.0f);
  return img;
}

void write_checkpoint(const std::filesystem::path& file, const Checkpoint& c) {
  if (c.seeds.empty() || c.seeds.size() > kMaxSeeds) throw Error(file.string(), "checkpoint without a seed");
  Header h{};
  std::memcpy(h.magic, kMagic, sizeof(kMagic));
  h.width = c.width;
  h.height = c.height;
  h.spp = c.spp;
  h.max_depth = c.max_depth;
  h.seed = c.seeds[0];
  h.seed_count = static_cast<std::uint32_t>(c.seeds.size());
  const std::span<const std::uint32_t> more_seeds(c.seeds.begin() + 1, c.seeds.end());
  h.scene_hash = c.scene_hash;
  h.rays = c.rays;
  h.rays_hit = c.rays_hit;
  h.bad_samples = c.bad_samples;
  h.seconds = c.seconds;
  write_atomically(file, [&](const std::filesystem::path& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    const std::size_t bytes = c.accum.size() * sizeof(vec4);
    const std::size_t seed_bytes = more_seeds.size() * sizeof(std::uint32_t);
    std::uint64_t sum = fnv1a(c.accum.data(), bytes, fnv1a(more_seeds.data(), seed_bytes, fnv1a(&h, sizeof(h))));
    out.write(reinterpret_cast<const char*>(&h), sizeof(h));
    out.write(reinterpret_cast<const char*>(more_seeds.data()), static_cast<std::streamsize>(seed_bytes));
    out.write(reinterpret_cast<const char*>(c.accum.data()), static_cast<std::streamsize>(bytes));
    out.write(reinterpret_cast<const char*>(&sum), sizeof(sum));
    if (!out) throw Error(file.string(), "cannot write checkpoint");
  });
}

Checkpoint read_checkpoint(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw Error(file.string(), "cannot open checkpoint");
  Header h{};
  in.read(reinterpret_cast<char*>(&h), sizeof(h));
  const bool version_one = in && std::memcmp(h.magic, kMagicOne, sizeof(kMagicOne)) == 0;
  if (!in || (!version_one && std::memcmp(h.magic, kMagic, sizeof(kMagic)) != 0))
    throw Error(file.string(), "not an octrace checkpoint");
  if (h.width == 0 || h.height == 0 || h.width > 32768 || h.height > 32768)
    throw Error(file.string(), "checkpoint has an impossible image size");
  const std::uint32_t seed_count = version_one ? 1u : h.seed_count;
  if (seed_count == 0 || seed_count > kMaxSeeds) throw Error(file.string(), "checkpoint has an impossible seed count");
  // The size the header promises, checked before allocating it: a damaged header must not
  // ask for gigabytes.
  const std::uint64_t expected = sizeof(Header) + (seed_count - 1ull) * sizeof(std::uint32_t) +
                                 std::uint64_t(h.width) * h.height * sizeof(vec4) + sizeof(std::uint64_t);
  std::error_code ec;
  const std::uint64_t actual = std::filesystem::file_size(file, ec);
  if (!ec && actual < expected) throw Error(file.string(), "checkpoint is truncated");
  if (!ec && actual > expected) throw Error(file.string(), "checkpoint has trailing bytes");
  Checkpoint c;
  c.width = h.width;
  c.height = h.height;
  c.spp = h.spp;
  c.max_depth = h.max_depth;
  c.seeds.assign(seed_count, h.seed);
  const std::size_t seed_bytes = (seed_count - 1u) * sizeof(std::uint32_t);
  in.read(reinterpret_cast<char*>(c.seeds.data() + 1), static_cast<std::streamsize>(seed_bytes));
  c.scene_hash = h.scene_hash;
  c.rays = h.rays;
  c.rays_hit = h.rays_hit;
  c.bad_samples = h.bad_samples;
  c.seconds = h.seconds;
  c.accum.resize(static_cast<std::size_t>(h.width) * h.height);
  const std::size_t bytes = c.accum.size() * sizeof(vec4);
  in.read(reinterpret_cast<char*>(c.accum.data()), static_cast<std::streamsize>(bytes));
  std::uint64_t sum = 0;
  in.read(reinterpret_cast<char*>(&sum), sizeof(sum));
  if (!in) throw Error(file.string(), "checkpoint is truncated");
  if (in.peek() != std::char_traits<char>::eof()) throw Error(file.string(), "checkpoint has trailing bytes");
  if (sum != fnv1a(c.accum.data(), bytes, fnv1a(c.seeds.data() + 1, seed_bytes, fnv1a(&h, sizeof(h)))))
    throw Error(file.string(), "checkpoint is damaged (checksum)");
  return c;
}

Checkpoint merge_checkpoints(const std::vector<Checkpoint>& parts, const std::vector<std::string>& names) {
  if (parts.empty()) throw Error("merge: no checkpoints given");
  Checkpoint out = parts[0];
  std::map<std::uint32_t, std::size_t> seeds;  // seed -> the part holding it
  for (std::size_t i = 0; i < parts.size(); ++i) {
    for (std::uint32_t seed : parts[i].seeds) {
      auto [at, fresh] = seeds.emplace(seed, i);
      if (fresh) continue;
      const std::string where = at->second == i ? "itself" : names[at->second];
      throw Error(names[i], fmt::format("repeats seed {} of {}: its samples would be counted twice", seed, where));
    }
  }
  for (std::size_t i = 1; i < parts.size(); ++i) {
    const Checkpoint& p = parts[i];
    const std::string& name = names[i];
    if (p.width != out.width || p.height != out.height) {
      throw Error(name, fmt::format("is {}x{}, {} is {}x{}", p.width, p.height, names[0], out.width, out.height));
    }
    if (p.scene_hash != out.scene_hash)
      throw Error(name, fmt::format("was rendered from another scene (its file or its meshes) than {}", names[0]));
    if (p.max_depth != out.max_depth)
      throw Error(name, fmt::format("has max_depth {}, {} has {}", p.max_depth, names[0], out.max_depth));
    out.seeds.insert(out.seeds.end(), p.seeds.begin(), p.seeds.end());
    for (std::size_t k = 0; k < out.accum.size(); ++k) out.accum[k] += p.accum[k];
    out.spp += p.spp;
    out.rays += p.rays;
    out.rays_hit += p.rays_hit;
    out.bad_samples += p.bad_samples;
    out.seconds += p.seconds;
  }
  return out;
}

}  // namespace ot
