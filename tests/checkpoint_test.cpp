// checkpoint.cpp: round trip, damage detection, and merging by sample weight.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "render/checkpoint.h"

namespace ot {
namespace {

std::filesystem::path temp(const char* name) { return std::filesystem::temp_directory_path() / name; }

Checkpoint sample(std::uint32_t seed, std::uint32_t spp, float value) {
  Checkpoint c;
  c.width = 4;
  c.height = 3;
  c.spp = spp;
  c.max_depth = 5;
  c.seed = seed;
  c.scene_hash = hash_text("scene");
  c.rays = 100 * spp;
  c.rays_hit = 90 * spp;
  c.seconds = 0.5 * spp;
  c.accum.assign(12, vec4(value * static_cast<float>(spp), 0.0f, 1.0f, static_cast<float>(spp)));
  return c;
}

TEST(Checkpoint, RoundTrip) {
  Checkpoint c = sample(3, 10, 0.25f);
  write_checkpoint(temp("octrace-test.ckpt"), c);
  Checkpoint back = read_checkpoint(temp("octrace-test.ckpt"));
  EXPECT_EQ(back.width, 4u);
  EXPECT_EQ(back.spp, 10u);
  EXPECT_EQ(back.seed, 3u);
  EXPECT_EQ(back.scene_hash, c.scene_hash);
  EXPECT_EQ(back.rays, 1000u);
  EXPECT_EQ(back.accum, c.accum);
  EXPECT_FLOAT_EQ(back.image().at(1, 1).x, 0.25f);
}

TEST(Checkpoint, DamageIsDetected) {
  auto file = temp("octrace-damaged.ckpt");
  write_checkpoint(file, sample(3, 10, 0.25f));
  auto size = std::filesystem::file_size(file);
  {
    std::fstream f(file, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(size / 2));
    f.put('\x7f');
  }
  EXPECT_THROW(read_checkpoint(file), Error);
  std::filesystem::resize_file(file, size / 2);
  EXPECT_THROW(read_checkpoint(file), Error);
  std::ofstream(temp("octrace-not.ckpt")) << "hello";
  EXPECT_THROW(read_checkpoint(temp("octrace-not.ckpt")), Error);
}

TEST(Checkpoint, MergeWeightsBySamples) {
  Checkpoint a = sample(1, 10, 1.0f), b = sample(2, 30, 2.0f);
  Checkpoint m = merge_checkpoints({a, b}, {"a", "b"});
  EXPECT_EQ(m.spp, 40u);
  EXPECT_EQ(m.rays, 4000u);
  EXPECT_FLOAT_EQ(m.image().at(0, 0).x, (10 * 1.0f + 30 * 2.0f) / 40.0f);
}

TEST(Checkpoint, MergeRefusesMismatches) {
  Checkpoint a = sample(1, 10, 1.0f);
  Checkpoint same_seed = sample(1, 10, 1.0f), other_size = sample(2, 10, 1.0f), other_scene = sample(3, 10, 1.0f),
             other_depth = sample(4, 10, 1.0f);
  other_size.width = 5;
  other_size.accum.resize(15);
  other_scene.scene_hash ^= 1;
  other_depth.max_depth = 2;
  for (const Checkpoint& bad : {same_seed, other_size, other_scene, other_depth}) {
    EXPECT_THROW(merge_checkpoints({a, bad}, {"a", "bad"}), Error);
  }
}

}  // namespace
}  // namespace ot
