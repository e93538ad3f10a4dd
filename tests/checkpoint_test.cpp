// checkpoint.cpp: round trip, damage detection, merging by sample weight, merged
// checkpoints that keep their sample ranges, shards of one sequence joining, overlaps
// refused, version-01, -02 and -03 files, adaptive sampling's state (kept, checked, and
// refused by merge), and the scene hash.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "render/checkpoint.h"
#include "scene/scene.h"

namespace ot {
namespace {

std::filesystem::path temp(const char* name) { return std::filesystem::temp_directory_path() / name; }

Checkpoint sample(std::uint32_t seed, std::uint32_t spp, float value, std::uint32_t first = 0) {
  Checkpoint c;
  c.width = 4;
  c.height = 3;
  c.spp = spp;
  c.max_depth = 5;
  c.ranges = {{seed, 0u, first, spp}};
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
  EXPECT_EQ(back.ranges, c.ranges);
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

TEST(Checkpoint, MergedCheckpointKeepsEveryRange) {
  // a + b merged, written and read back, refuses b again (its samples would count twice)
  // and takes c.
  auto file = temp("octrace-merged.ckpt");
  Checkpoint a = sample(1, 2, 1.0f), b = sample(2, 3, 1.0f), c = sample(3, 4, 1.0f);
  write_checkpoint(file, merge_checkpoints({a, b}, {"a", "b"}));
  Checkpoint ab = read_checkpoint(file);
  EXPECT_EQ(ab.ranges, (std::vector<SampleRange>{{1u, 0u, 0u, 2u}, {2u, 0u, 0u, 3u}}));
  EXPECT_EQ(ab.spp, 5u);
  try {
    merge_checkpoints({ab, b}, {"ab", "b"});
    ADD_FAILURE() << "a seed merged twice";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("b: repeats samples 0..2 of seed 2 (sobol) of ab"), std::string::npos)
        << e.what();
  }
  Checkpoint abc = merge_checkpoints({ab, c}, {"ab", "c"});
  EXPECT_EQ(abc.ranges.size(), 3u);
  EXPECT_EQ(abc.spp, 9u);
}

TEST(Checkpoint, ShardsOfOneSequenceJoinIntoOneRange) {
  Checkpoint a = sample(1, 10, 1.0f, 0), b = sample(1, 30, 2.0f, 10), c = sample(1, 4, 2.0f, 40);
  Checkpoint m = merge_checkpoints({c, a, b}, {"c", "a", "b"});
  EXPECT_EQ(m.ranges, (std::vector<SampleRange>{{1u, 0u, 0u, 44u}}));
  EXPECT_EQ(m.spp, 44u);
  // A gap stays two ranges; another sampler or seed at the same indices is other samples.
  Checkpoint gap = merge_checkpoints({a, c}, {"a", "c"});
  EXPECT_EQ(gap.ranges, (std::vector<SampleRange>{{1u, 0u, 0u, 10u}, {1u, 0u, 40u, 4u}}));
  Checkpoint other = sample(1, 10, 1.0f, 0);
  other.ranges[0].sampler = 1u;
  EXPECT_EQ(merge_checkpoints({a, other, sample(2, 10, 1.0f)}, {"a", "o", "s"}).ranges.size(), 3u);
}

TEST(Checkpoint, OverlappingRangesAreRefused) {
  Checkpoint a = sample(1, 10, 1.0f, 0), b = sample(1, 10, 1.0f, 5), c = sample(1, 1, 1.0f, 9);
  for (const Checkpoint& bad : {b, c}) {
    try {
      merge_checkpoints({a, sample(3, 2, 1.0f), bad}, {"a", "s", "bad"});
      ADD_FAILURE() << "overlap merged";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("bad: repeats samples"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("of seed 1 (sobol) of a"), std::string::npos) << e.what();
    }
  }
  EXPECT_NO_THROW(merge_checkpoints({a, sample(1, 3, 1.0f, 10)}, {"a", "next"}));
}

// A checkpoint of an earlier version, written byte by byte: header, more seeds (02),
// accumulation, FNV-1a over all of it.
std::filesystem::path legacy_file(const char* magic, const Checkpoint& c, std::uint32_t seed,
                                  const std::vector<std::uint32_t>& more_seeds) {
  std::string bytes(8 + 6 * 4 + 4 * 8 + 8, '\0');
  std::memcpy(bytes.data(), magic, 8);
  const std::uint32_t count = static_cast<std::uint32_t>(more_seeds.size()) + 1u;
  const std::uint32_t words[6] = {c.width, c.height, c.spp, c.max_depth, seed, magic[7] == '2' ? count : 0u};
  const std::uint64_t longs[4] = {c.scene_hash, c.rays, c.rays_hit, c.bad_samples};
  std::memcpy(bytes.data() + 8, words, sizeof(words));
  std::memcpy(bytes.data() + 32, longs, sizeof(longs));
  std::memcpy(bytes.data() + 64, &c.seconds, sizeof(c.seconds));
  bytes.append(reinterpret_cast<const char*>(more_seeds.data()), more_seeds.size() * sizeof(std::uint32_t));
  bytes.append(reinterpret_cast<const char*>(c.accum.data()), c.accum.size() * sizeof(vec4));
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char ch : bytes) h = (h ^ ch) * 1099511628211ull;
  bytes.append(reinterpret_cast<const char*>(&h), sizeof(h));
  auto file = temp(magic[7] == '2' ? "octrace-v2.ckpt" : "octrace-v1.ckpt");
  std::ofstream(file, std::ios::binary) << bytes;
  return file;
}

TEST(Checkpoint, ReadsVersionOne) {
  Checkpoint c = sample(7, 2, 0.5f);
  Checkpoint back = read_checkpoint(legacy_file("OTCKPT01", c, 7u, {}));
  // Before samplers: the independent sampler, from sample 0.
  EXPECT_EQ(back.ranges, (std::vector<SampleRange>{{7u, 1u, 0u, 2u}}));
  EXPECT_EQ(back.spp, 2u);
  EXPECT_EQ(back.accum, c.accum);
}

TEST(Checkpoint, ReadsVersionTwoMergesAsOpenRanges) {
  Checkpoint c = sample(7, 6, 0.5f);
  Checkpoint back = read_checkpoint(legacy_file("OTCKPT02", c, 7u, {8u}));
  ASSERT_EQ(back.ranges.size(), 2u);
  EXPECT_EQ(back.ranges[1].seed, 8u);
  EXPECT_EQ(back.ranges[1].count, SampleRange::kOpenCount);
  Checkpoint again = sample(8, 1, 0.5f, 1000);
  again.ranges[0].sampler = 1u;
  EXPECT_THROW(merge_checkpoints({back, again}, {"old", "again"}), Error);
  EXPECT_NO_THROW(merge_checkpoints({back, sample(8, 1, 0.5f)}, {"old", "sobol"}));
}

// Version 03: the header's word 4 is the range count, four words per range follow.
TEST(Checkpoint, ReadsVersionThree) {
  Checkpoint c = sample(7, 6, 0.5f, 4);
  Checkpoint back = read_checkpoint(legacy_file("OTCKPT03", c, 1u, {7u, 0u, 4u, 6u}));
  EXPECT_EQ(back.ranges, c.ranges);
  EXPECT_EQ(back.accum, c.accum);
  EXPECT_FALSE(back.adaptive());
}

Checkpoint adaptive_sample() {
  Checkpoint c = sample(2, 40, 0.5f);
  c.noise_threshold = 0.02f;
  c.min_spp = 16;
  c.half.assign(12, vec4(0.3f, 0.1f, 0.2f, 20.0f));
  c.converged = {1, 0, 0, 1, 1, 1, 0, 0, 0, 0, 1, 1};
  return c;
}

TEST(Checkpoint, AdaptiveStateRoundTripsAndIsChecked) {
  const Checkpoint c = adaptive_sample();
  const auto file = temp("octrace-adaptive.ckpt");
  write_checkpoint(file, c);
  Checkpoint back = read_checkpoint(file);
  EXPECT_TRUE(back.adaptive());
  EXPECT_EQ(back.noise_threshold, 0.02f);
  EXPECT_EQ(back.min_spp, 16u);
  EXPECT_EQ(back.half, c.half);
  EXPECT_EQ(back.converged, c.converged);
  EXPECT_EQ(back.accum, c.accum);
  // Not adaptive: no buffers written, none read.
  write_checkpoint(file, sample(2, 40, 0.5f));
  EXPECT_EQ(std::filesystem::file_size(file) + 12 * (sizeof(vec4) + 1), [&] {
    write_checkpoint(temp("octrace-adaptive2.ckpt"), c);
    return std::filesystem::file_size(temp("octrace-adaptive2.ckpt"));
  }());
  Checkpoint missing = c;
  missing.half.clear();
  EXPECT_THROW(write_checkpoint(file, missing), Error);
  Checkpoint flag = c;
  flag.converged[3] = 2;
  write_checkpoint(file, flag);
  try {
    read_checkpoint(file);
    ADD_FAILURE() << "read a flag of 2";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("impossible converged flags"), std::string::npos) << e.what();
  }
  Checkpoint no_minimum = c;
  no_minimum.min_spp = 0;
  write_checkpoint(file, no_minimum);
  EXPECT_THROW(read_checkpoint(file), Error);
}

TEST(Checkpoint, MergeRefusesAdaptiveRenders) {
  try {
    merge_checkpoints({sample(1, 4, 0.5f), adaptive_sample()}, {"plain", "adaptive"});
    ADD_FAILURE() << "merged an adaptive render";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("adaptive: was rendered with adaptive sampling (noise threshold 0.02)"),
              std::string::npos)
        << e.what();
  }
}

TEST(Checkpoint, SceneHashCoversTheMeshes) {
  auto mesh = std::make_shared<Mesh>();
  mesh->positions = {vec3(0, 0, 0), vec3(1, 0, 0), vec3(0, 1, 0)};
  mesh->faces = {glm::uvec3(0, 1, 2)};
  mesh->face_material = {0};
  mesh->materials = {MeshMaterial{}};
  Scene s;
  Object o;
  o.kind = Object::Kind::Mesh;
  o.mesh = mesh;
  s.objects.push_back(o);
  const std::uint64_t before = hash_scene("text", s);
  EXPECT_EQ(hash_scene("text", s), before);
  EXPECT_NE(hash_scene("other text", s), before);
  auto moved = std::make_shared<Mesh>(*mesh);
  moved->positions[2].y = 2.0f;
  s.objects[0].mesh = moved;
  EXPECT_NE(hash_scene("text", s), before);
}

}  // namespace
}  // namespace ot
