// Checkpoint: everything needed to continue a render or merge it with others: the image
// size, the seeds and depth it was rendered with, a hash of the scene (its file and the
// meshes it loads), the samples done, the counters, and the accumulation buffer (per pixel:
// rgb sum, sample count). Binary, little endian, with a checksum; written atomically.
// A render's checkpoint has one seed; a merged one keeps every seed it holds samples of, so
// that merging it again refuses any of them a second time.
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/math.h"
#include "image/image.h"

namespace ot {

class Scene;

struct Checkpoint {
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  std::uint32_t spp = 0;  // samples per pixel done
  std::uint32_t max_depth = 0;
  std::vector<std::uint32_t> seeds;  // one per render merged in (a render's own: one)
  std::uint64_t scene_hash = 0;      // hash_scene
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
// The scene file's text and what its meshes loaded (positions, normals, faces, materials):
// a checkpoint of an edited mesh is not resumed or merged as if it were the same scene.
std::uint64_t hash_scene(const std::string& text, const Scene& scene);

// Sums checkpoints of the same scene, size and depth (different seeds): the image of all their samples.
Checkpoint merge_checkpoints(const std::vector<Checkpoint>& parts, const std::vector<std::string>& names);

}  // namespace ot
