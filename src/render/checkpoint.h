// Checkpoint: everything needed to continue a render or merge it with others: the image
// size and depth, which samples it holds (per seed and sampler, a range of sample indices),
// a hash of the scene (its file and the meshes it loads), the counters, and the
// accumulation buffer (per pixel: rgb sum, sample count). Binary, little endian, with a
// checksum; written atomically. A render's checkpoint holds one range; a merged one keeps
// every range it holds, so that merging it again refuses any sample a second time. An
// adaptive render's also holds its noise threshold and minimum spp, the even samples'
// sums and which pixels passed the last convergence test (render/adaptive.h).
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/math.h"
#include "image/image.h"

namespace ot {

class Scene;

// Sample indices first .. first + count - 1 of the sequence of one seed and sampler
// (SamplerKind). Checkpoints of version 01 and 02 (before samplers) read as the
// independent sampler from index 0; a merged 02 file's per-seed counts are unknown, so its
// ranges are open-ended (kOpenCount).
struct SampleRange {
  static constexpr std::uint32_t kOpenCount = 0xFFFFFFFFu;
  std::uint32_t seed = 0;
  std::uint32_t sampler = 0;
  std::uint32_t first = 0;
  std::uint32_t count = 0;

  std::uint64_t end() const { return count == kOpenCount ? ~0ull : std::uint64_t(first) + count; }
  bool overlaps(const SampleRange& o) const;
  std::string describe() const;  // "samples 0..63 of seed 2 (sobol)"
  bool operator==(const SampleRange&) const = default;
};

struct Checkpoint {
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  std::uint32_t spp = 0;  // samples per pixel done
  std::uint32_t max_depth = 0;
  std::vector<SampleRange> ranges;  // one per render merged in (a render's own: one)
  std::uint64_t scene_hash = 0;     // hash_scene
  std::uint64_t rays = 0;
  std::uint64_t rays_hit = 0;
  std::uint64_t bad_samples = 0;
  double seconds = 0.0;  // rendering time spent so far
  std::vector<vec4> accum;
  // Adaptive sampling: the threshold (0: off) and the minimum spp it ran with; then, per
  // pixel, the even samples' sums and whether the pixel passed the last test (0 or 1).
  float noise_threshold = 0.0f;
  std::uint32_t min_spp = 0;
  std::vector<vec4> half;
  std::vector<std::uint8_t> converged;

  bool adaptive() const { return noise_threshold > 0.0f; }
  Image image() const;
};

void write_checkpoint(const std::filesystem::path& file, const Checkpoint& c);
Checkpoint read_checkpoint(const std::filesystem::path& file);  // throws ot::Error on any damage
std::uint64_t hash_text(const std::string& text);               // FNV-1a, 64 bits
// The scene file's text and what its meshes loaded (positions, normals, faces, materials):
// a checkpoint of an edited mesh is not resumed or merged as if it were the same scene.
std::uint64_t hash_scene(const std::string& text, const Scene& scene);

// Sums checkpoints of the same scene, size and depth whose samples do not overlap: the
// image of all their samples. Ranges that continue each other (same seed and sampler)
// become one, so the shards of one render merge into the checkpoint of that render.
// Adaptive renders are refused: each pixel holds as many samples as that render's own
// noise asked for, so a sum would be no render's image and could not be resumed as one.
Checkpoint merge_checkpoints(const std::vector<Checkpoint>& parts, const std::vector<std::string>& names);

}  // namespace ot
