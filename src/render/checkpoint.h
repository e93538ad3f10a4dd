// Checkpoint: everything needed to continue a render or merge it with others: the image
// size, the seed and depth it was rendered with, a hash of the scene file, the samples
// done, the counters, and the accumulation buffer (per pixel: rgb sum, sample count).
// Binary, little endian, with a checksum; written atomically.
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/math.h"
#include "image/image.h"

namespace ot {

struct Checkpoint {
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  std::uint32_t spp = 0;  // samples per pixel done
  std::uint32_t max_depth = 0;
  std::uint32_t seed = 0;
  std::uint64_t scene_hash = 0;  // of the scene file's text
  std::uint64_t rays = 0;
  std::uint64_t rays_hit = 0;
  std::uint64_t bad_samples = 0;
  double seconds = 0.0;  // rendering time spent so far
  std::vector<vec4> accum;

  Image image() const;
};

void write_checkpoint(const std::filesystem::path& file, const Checkpoint& c);
Checkpoint read_checkpoint(const std::filesystem::path& file);  // throws ot::Error on any damage
std::uint64_t hash_text(const std::string& text);               // FNV-1a, 64 bits

// Sums checkpoints of the same scene, size and depth (different seeds): the image of all their samples.
Checkpoint merge_checkpoints(const std::vector<Checkpoint>& parts, const std::vector<std::string>& names);

}  // namespace ot
