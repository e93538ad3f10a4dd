#include "render/checkpoint.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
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

// Version 04 follows the header with four words per sample range, then four words of
// adaptive sampling (the threshold's bits, the minimum spp, 0, 0), the accumulation and,
// where the threshold is above 0, the even samples' sums (a vec4 per pixel) and the
// converged flags (a byte per pixel). 03 has neither the adaptive words nor the buffers; 02
// follows the header with seed_count - 1 more seeds; 01 (one seed) has none. All four are
// read, 04 is written.
constexpr char kMagic[8] = {'O', 'T', 'C', 'K', 'P', 'T', '0', '4'};
constexpr char kMagicThree[8] = {'O', 'T', 'C', 'K', 'P', 'T', '0', '3'};
constexpr char kMagicTwo[8] = {'O', 'T', 'C', 'K', 'P', 'T', '0', '2'};
constexpr char kMagicOne[8] = {'O', 'T', 'C', 'K', 'P', 'T', '0', '1'};
constexpr std::uint32_t kMaxRanges = 1u << 20;
constexpr std::uint32_t kLegacySampler = static_cast<std::uint32_t>(SamplerKind::Independent);

struct Header {
  char magic[8];
  std::uint32_t width, height, spp, max_depth;
  std::uint32_t word4, word5;  // 04, 03: range count, 0; 02: the first seed, the seed count; 01: the seed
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

namespace {

// The bytes after the header, in file order (the checksum covers the header and them).
struct Body {
  std::vector<std::uint32_t> words;  // the ranges (or seeds), then 04's adaptive words
  std::vector<vec4> accum, half;
  std::vector<std::uint8_t> converged;

  template <class F>
  void each(F f) {
    f(words.data(), words.size() * sizeof(std::uint32_t));
    f(accum.data(), accum.size() * sizeof(vec4));
    f(half.data(), half.size() * sizeof(vec4));
    f(converged.data(), converged.size());
  }
  std::uint64_t checksum(const Header& h) {
    std::uint64_t sum = fnv1a(&h, sizeof(h));
    each([&sum](const void* p, std::size_t n) { sum = fnv1a(p, n, sum); });
    return sum;
  }
};

constexpr std::size_t kAdaptiveWords = 4;

std::uint32_t float_bits(float f) {
  std::uint32_t u;
  std::memcpy(&u, &f, sizeof(u));
  return u;
}

float bits_float(std::uint32_t u) {
  float f;
  std::memcpy(&f, &u, sizeof(f));
  return f;
}

}  // namespace

void write_checkpoint(const std::filesystem::path& file, const Checkpoint& c) {
  if (c.ranges.empty() || c.ranges.size() > kMaxRanges) throw Error(file.string(), "checkpoint without samples");
  const std::size_t pixels = c.accum.size();
  if (c.adaptive() && (c.half.size() != pixels || c.converged.size() != pixels))
    throw Error(file.string(), "adaptive checkpoint without its buffers");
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
  Body body{range_words(c.ranges), c.accum, {}, {}};
  body.words.insert(body.words.end(), {float_bits(c.noise_threshold), c.adaptive() ? c.min_spp : 0u, 0u, 0u});
  if (c.adaptive()) {
    body.half = c.half;
    body.converged = c.converged;
  }
  const std::uint64_t sum = body.checksum(h);
  write_atomically(file, [&](const std::filesystem::path& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    out.write(reinterpret_cast<const char*>(&h), sizeof(h));
    body.each([&out](const void* p, std::size_t n) {
      out.write(static_cast<const char*>(p), static_cast<std::streamsize>(n));
    });
    out.write(reinterpret_cast<const char*>(&sum), sizeof(sum));
    if (!out) throw Error(file.string(), "cannot write checkpoint");
  });
}

namespace {

int checkpoint_version(const Header& h) {
  const char* magics[] = {kMagicOne, kMagicTwo, kMagicThree, kMagic};
  for (int v = 4; v >= 1; --v)
    if (std::memcmp(h.magic, magics[v - 1], sizeof(kMagic)) == 0) return v;
  return 0;
}

// The adaptive words' threshold and minimum, checked; whether the buffers follow.
void read_adaptive_words(const std::filesystem::path& file, const std::vector<std::uint32_t>& words, Checkpoint& c) {
  const std::uint32_t* a = words.data() + words.size() - kAdaptiveWords;
  c.noise_threshold = bits_float(a[0]);
  c.min_spp = a[1];
  if (!std::isfinite(c.noise_threshold) || c.noise_threshold < 0.0f || a[2] != 0 || a[3] != 0 ||
      (c.adaptive() && c.min_spp == 0) || (!c.adaptive() && c.min_spp != 0))
    throw Error(file.string(), "checkpoint has impossible adaptive sampling settings");
}

void copy_header(const Header& h, Checkpoint& c) {
  c.width = h.width;
  c.height = h.height;
  c.spp = h.spp;
  c.max_depth = h.max_depth;
  c.scene_hash = h.scene_hash;
  c.rays = h.rays;
  c.rays_hit = h.rays_hit;
  c.bad_samples = h.bad_samples;
  c.seconds = h.seconds;
}

}  // namespace

Checkpoint read_checkpoint(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw Error(file.string(), "cannot open checkpoint");
  Header h{};
  in.read(reinterpret_cast<char*>(&h), sizeof(h));
  const int version = in ? checkpoint_version(h) : 0;
  if (version == 0) throw Error(file.string(), "not an octrace checkpoint");
  if (h.width == 0 || h.height == 0 || h.width > 32768 || h.height > 32768)
    throw Error(file.string(), "checkpoint has an impossible image size");
  const std::uint32_t list = version >= 3 ? h.word4 : version == 2 ? h.word5 : 1u;  // ranges or seeds
  if (list == 0 || list > kMaxRanges) throw Error(file.string(), "checkpoint has an impossible range count");
  const std::uint64_t word_count = version >= 3 ? 4ull * list + (version == 4 ? kAdaptiveWords : 0) : list - 1ull;
  const std::uint64_t pixels = std::uint64_t(h.width) * h.height;
  Body body;
  body.words.resize(word_count);
  in.read(reinterpret_cast<char*>(body.words.data()), static_cast<std::streamsize>(word_count * 4));
  Checkpoint c;
  if (version == 4 && in) read_adaptive_words(file, body.words, c);
  // The size the header promises, checked before allocating it: a damaged header must not
  // ask for gigabytes.
  const std::uint64_t per_pixel = sizeof(vec4) + (c.adaptive() ? sizeof(vec4) + 1 : 0);
  const std::uint64_t expected = sizeof(Header) + word_count * sizeof(std::uint32_t) + pixels * per_pixel + 8;
  std::error_code ec;
  const std::uint64_t actual = std::filesystem::file_size(file, ec);
  if (!ec && actual < expected) throw Error(file.string(), "checkpoint is truncated");
  if (!ec && actual > expected) throw Error(file.string(), "checkpoint has trailing bytes");
  body.accum.resize(pixels);
  if (c.adaptive()) {
    body.half.resize(pixels);
    body.converged.resize(pixels);
  }
  const auto read = [&in](void* p, std::size_t n) { in.read(static_cast<char*>(p), static_cast<std::streamsize>(n)); };
  read(body.accum.data(), body.accum.size() * sizeof(vec4));
  read(body.half.data(), body.half.size() * sizeof(vec4));
  read(body.converged.data(), body.converged.size());
  std::uint64_t sum = 0;
  in.read(reinterpret_cast<char*>(&sum), sizeof(sum));
  if (!in) throw Error(file.string(), "checkpoint is truncated");
  if (in.peek() != std::char_traits<char>::eof()) throw Error(file.string(), "checkpoint has trailing bytes");
  if (sum != body.checksum(h)) throw Error(file.string(), "checkpoint is damaged (checksum)");
  for (std::uint8_t f : body.converged)
    if (f > 1) throw Error(file.string(), "checkpoint has impossible converged flags");
  copy_header(h, c);
  c.accum = std::move(body.accum);
  c.half = std::move(body.half);
  c.converged = std::move(body.converged);
  if (version >= 3) {
    for (std::size_t i = 0; i + 4 <= 4ull * list; i += 4)
      c.ranges.push_back({body.words[i], body.words[i + 1], body.words[i + 2], body.words[i + 3]});
  } else {
    c.ranges = legacy_ranges(h.word4, body.words, h.spp);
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
  for (std::size_t i = 0; i < parts.size(); ++i) {
    if (!parts[i].adaptive()) continue;
    throw Error(names[i], fmt::format("was rendered with adaptive sampling (noise threshold {}): each pixel holds as "
                                      "many samples as that render's noise asked for, so merged it would be no "
                                      "render's image; merge renders without --noise-threshold",
                                      parts[i].noise_threshold));
  }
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
