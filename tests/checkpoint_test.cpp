// checkpoint.cpp: round trip, damage detection, merging by sample weight, merged
// checkpoints that keep their seeds, version-01 files, and the scene hash.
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

Checkpoint sample(std::uint32_t seed, std::uint32_t spp, float value) {
  Checkpoint c;
  c.width = 4;
  c.height = 3;
  c.spp = spp;
  c.max_depth = 5;
  c.seeds = {seed};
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
  EXPECT_EQ(back.seeds, std::vector<std::uint32_t>{3u});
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

TEST(Checkpoint, MergedCheckpointKeepsEverySeed) {
  // a + b merged, written and read back, refuses b again (its samples would count twice)
  // and takes c.
  auto file = temp("octrace-merged.ckpt");
  Checkpoint a = sample(1, 2, 1.0f), b = sample(2, 3, 1.0f), c = sample(3, 4, 1.0f);
  write_checkpoint(file, merge_checkpoints({a, b}, {"a", "b"}));
  Checkpoint ab = read_checkpoint(file);
  EXPECT_EQ(ab.seeds, (std::vector<std::uint32_t>{1u, 2u}));
  EXPECT_EQ(ab.spp, 5u);
  try {
    merge_checkpoints({ab, b}, {"ab", "b"});
    ADD_FAILURE() << "a seed merged twice";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("b: repeats seed 2 of ab"), std::string::npos) << e.what();
  }
  Checkpoint abc = merge_checkpoints({ab, c}, {"ab", "c"});
  EXPECT_EQ(abc.seeds, (std::vector<std::uint32_t>{1u, 2u, 3u}));
  EXPECT_EQ(abc.spp, 9u);
}

TEST(Checkpoint, ReadsVersionOne) {
  // Version 01 (one seed, no seed list): header, accumulation, FNV-1a over both.
  Checkpoint c = sample(7, 2, 0.5f);
  std::string bytes(8 + 6 * 4 + 4 * 8 + 8, '\0');
  std::memcpy(bytes.data(), "OTCKPT01", 8);
  const std::uint32_t words[6] = {c.width, c.height, c.spp, c.max_depth, 7u, 0u};
  const std::uint64_t longs[4] = {c.scene_hash, c.rays, c.rays_hit, c.bad_samples};
  std::memcpy(bytes.data() + 8, words, sizeof(words));
  std::memcpy(bytes.data() + 32, longs, sizeof(longs));
  std::memcpy(bytes.data() + 64, &c.seconds, sizeof(c.seconds));
  bytes.append(reinterpret_cast<const char*>(c.accum.data()), c.accum.size() * sizeof(vec4));
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char ch : bytes) h = (h ^ ch) * 1099511628211ull;
  bytes.append(reinterpret_cast<const char*>(&h), sizeof(h));
  auto file = temp("octrace-v1.ckpt");
  std::ofstream(file, std::ios::binary) << bytes;
  Checkpoint back = read_checkpoint(file);
  EXPECT_EQ(back.seeds, std::vector<std::uint32_t>{7u});
  EXPECT_EQ(back.spp, 2u);
  EXPECT_EQ(back.accum, c.accum);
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
