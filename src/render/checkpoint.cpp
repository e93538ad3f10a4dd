#include "render/checkpoint.h"

#include <fmt/format.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <set>
#include <tuple>

#include "core/atomic_file.h"
#include "core/error.h"
#include "render/sampler_kind.h"
#include "scene/scene.h"

namespace ot {
namespace {

// Version 03 follows the header with four words per sample range; 02 with seed_count - 1
// more seeds; 01 (one seed) has none. All three are read, 03 is written.
constexpr char kMagic[8] = {'O', 'T', 'C', 'K', 'P', 'T', '0', '3'};
constexpr char kMagicTwo[8] = {'O', 'T', 'C', 'K', 'P', 'T', '0', '2'};
constexpr char kMagicOne[8] = {'O', 'T', 'C', 'K', 'P', 'T', '0', '1'};
constexpr std::uint32_t kMaxRanges = 1u << 20;
constexpr std::uint32_t kLegacySampler = static_cast<std::uint32_t>(SamplerKind::Independent);

struct Header {
  char magic[8];
  std::uint32_t width, height, spp, max_depth;
  std::uint32_t word4, word5;  // 03: range count, 0; 02: the first seed, the seed count; 01: the seed
  std::uint64_t scene_hash, rays, rays_hit, bad_samples;
  double seconds;
};

std::uint64_t fnv1a(const void* data, std::size_t n, std::uint64_t h = 1469598103934665603ull) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ull;
  return h;
}

std::vector<std::uint32_t> range_words(const std::vector<SampleRange>& ranges) {
  std::vector<std::uint32_t> words;
  for (const SampleRange& r : ranges) words.insert(words.end(), {r.seed, r.sampler, r.first, r.count});
  return words;
}

// The ranges a file of version 01 or 02 holds: its seeds, rendered by the sampler of then.
std::vector<SampleRange> legacy_ranges(std::uint32_t first_seed, const std::vector<std::uint32_t>& more_seeds,
                                       std::uint32_t spp) {
  std::vector<SampleRange> ranges = {{first_seed, kLegacySampler, 0, spp}};
  for (std::uint32_t seed : more_seeds) ranges.push_back({seed, kLegacySampler, 0, SampleRange::kOpenCount});
  if (ranges.size() > 1) ranges[0].count = SampleRange::kOpenCount;
  return ranges;
}

void check_ranges(const std::filesystem::path& file, const std::vector<SampleRange>& ranges, std::uint32_t spp) {
  std::uint64_t total = 0;
  for (const SampleRange& r : ranges) {
    if (r.count == SampleRange::kOpenCount) return;
    if (r.sampler >= kSamplerNames.size() || r.end() > (1ull << 32))
      throw Error(file.string(), "checkpoint has an impossible sample range");
    total += r.count;
  }
  if (total != spp)
    throw Error(file.string(), fmt::format("checkpoint's sample ranges hold {} spp, not {}", total, spp));
}

}  // namespace

bool SampleRange::overlaps(const SampleRange& o) const {
  return seed == o.seed && sampler == o.sampler && first < o.end() && o.first < end();
}

std::string SampleRange::describe() const {
  const std::string_view name = sampler < kSamplerNames.size() ? kSamplerNames[sampler] : "unknown";
  if (count == kOpenCount) return fmt::format("samples of seed {} ({})", seed, name);
  return fmt::format("samples {}..{} of seed {} ({})", first, end() - 1, seed, name);
}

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
  if (c.ranges.empty() || c.ranges.size() > kMaxRanges) throw Error(file.string(), "checkpoint without samples");
  Header h{};
  std::memcpy(h.magic, kMagic, sizeof(kMagic));
  h.width = c.width;
  h.height = c.height;
  h.spp = c.spp;
  h.max_depth = c.max_depth;
  h.word4 = static_cast<std::uint32_t>(c.ranges.size());
  h.scene_hash = c.scene_hash;
  h.rays = c.rays;
  h.rays_hit = c.rays_hit;
  h.bad_samples = c.bad_samples;
  h.seconds = c.seconds;
  const std::vector<std::uint32_t> words = range_words(c.ranges);
  write_atomically(file, [&](const std::filesystem::path& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    const std::size_t bytes = c.accum.size() * sizeof(vec4);
    const std::size_t word_bytes = words.size() * sizeof(std::uint32_t);
    std::uint64_t sum = fnv1a(c.accum.data(), bytes, fnv1a(words.data(), word_bytes, fnv1a(&h, sizeof(h))));
    out.write(reinterpret_cast<const char*>(&h), sizeof(h));
    out.write(reinterpret_cast<const char*>(words.data()), static_cast<std::streamsize>(word_bytes));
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
  const int version = !in                                                       ? 0
                      : std::memcmp(h.magic, kMagic, sizeof(kMagic)) == 0       ? 3
                      : std::memcmp(h.magic, kMagicTwo, sizeof(kMagicTwo)) == 0 ? 2
                      : std::memcmp(h.magic, kMagicOne, sizeof(kMagicOne)) == 0 ? 1
                                                                                : 0;
  if (version == 0) throw Error(file.string(), "not an octrace checkpoint");
  if (h.width == 0 || h.height == 0 || h.width > 32768 || h.height > 32768)
    throw Error(file.string(), "checkpoint has an impossible image size");
  const std::uint32_t list = version == 3 ? h.word4 : version == 2 ? h.word5 : 1u;  // ranges or seeds
  if (list == 0 || list > kMaxRanges) throw Error(file.string(), "checkpoint has an impossible range count");
  const std::uint64_t word_count = version == 3 ? 4ull * list : list - 1ull;
  // The size the header promises, checked before allocating it: a damaged header must not
  // ask for gigabytes.
  const std::uint64_t expected = sizeof(Header) + word_count * sizeof(std::uint32_t) +
                                 std::uint64_t(h.width) * h.height * sizeof(vec4) + sizeof(std::uint64_t);
  std::error_code ec;
  const std::uint64_t actual = std::filesystem::file_size(file, ec);
  if (!ec && actual < expected) throw Error(file.string(), "checkpoint is truncated");
  if (!ec && actual > expected) throw Error(file.string(), "checkpoint has trailing bytes");
  std::vector<std::uint32_t> words(word_count);
  const std::size_t word_bytes = words.size() * sizeof(std::uint32_t);
  in.read(reinterpret_cast<char*>(words.data()), static_cast<std::streamsize>(word_bytes));
  Checkpoint c;
  c.width = h.width;
  c.height = h.height;
  c.spp = h.spp;
  c.max_depth = h.max_depth;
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
  if (sum != fnv1a(c.accum.data(), bytes, fnv1a(words.data(), word_bytes, fnv1a(&h, sizeof(h)))))
    throw Error(file.string(), "checkpoint is damaged (checksum)");
  if (version == 3) {
    for (std::size_t i = 0; i < words.size(); i += 4)
      c.ranges.push_back({words[i], words[i + 1], words[i + 2], words[i + 3]});
  } else {
    c.ranges = legacy_ranges(h.word4, words, h.spp);
  }
  check_ranges(file, c.ranges, c.spp);
  return c;
}

namespace {

// Refuses any two ranges (of the same part or of two) that share a sample index.
void check_disjoint(const std::vector<Checkpoint>& parts, const std::vector<std::string>& names) {
  std::vector<std::pair<SampleRange, std::size_t>> all;  // range, the part holding it
  for (std::size_t i = 0; i < parts.size(); ++i)
    for (const SampleRange& r : parts[i].ranges) all.emplace_back(r, i);
  std::sort(all.begin(), all.end(), [](const auto& a, const auto& b) {
    return std::tie(a.first.seed, a.first.sampler, a.first.first) <
           std::tie(b.first.seed, b.first.sampler, b.first.first);
  });
  for (std::size_t k = 1; k < all.size(); ++k) {
    const auto& [prev, at] = all[k - 1];
    const auto& [r, i] = all[k];
    if (!prev.overlaps(r)) continue;
    const std::size_t later = std::max(at, i), earlier = std::min(at, i);
    const std::string where = later == earlier ? "itself" : names[earlier];
    throw Error(names[later], fmt::format("repeats {} of {}: they would be counted twice",
                                          (later == i ? r : prev).describe(), where));
  }
}

// Sorted, with ranges that continue each other joined.
std::vector<SampleRange> joined(std::vector<SampleRange> ranges) {
  std::sort(ranges.begin(), ranges.end(), [](const SampleRange& a, const SampleRange& b) {
    return std::tie(a.seed, a.sampler, a.first) < std::tie(b.seed, b.sampler, b.first);
  });
  std::vector<SampleRange> out;
  for (const SampleRange& r : ranges) {
    SampleRange* last = out.empty() ? nullptr : &out.back();
    if (last && last->count != SampleRange::kOpenCount && r.count != SampleRange::kOpenCount && last->seed == r.seed &&
        last->sampler == r.sampler && last->end() == r.first) {
      last->count += r.count;
    } else {
      out.push_back(r);
    }
  }
  return out;
}

}  // namespace

Checkpoint merge_checkpoints(const std::vector<Checkpoint>& parts, const std::vector<std::string>& names) {
  if (parts.empty()) throw Error("merge: no checkpoints given");
  check_disjoint(parts, names);
  Checkpoint out = parts[0];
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
    out.ranges.insert(out.ranges.end(), p.ranges.begin(), p.ranges.end());
    for (std::size_t k = 0; k < out.accum.size(); ++k) out.accum[k] += p.accum[k];
    out.spp += p.spp;
    out.rays += p.rays;
    out.rays_hit += p.rays_hit;
    out.bad_samples += p.bad_samples;
    out.seconds += p.seconds;
  }
  out.ranges = joined(out.ranges);
  return out;
}

}  // namespace ot
