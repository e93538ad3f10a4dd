// render_job.cpp: a stopped render writes its image and checkpoint (one stopped before
// its first sample writes nothing), a resumed render equals an uninterrupted one bit for
// bit (also a shard that starts past sample 0), shards of disjoint sample ranges merge into
// the single render of all of them, renders with different seeds merge into the image of
// all their samples, AOV layers hold a known plane's albedo, normal and depth, the
// statistics file holds every field, and outputs that cannot be written or that clash are
// refused before rendering. Adaptive sampling: deterministic, resumed bit for bit, the same
// under either dispatch, a flat image stops at the minimum, unconverged pixels keep their
// neighbours traced, the noise at a light's edge takes more samples than a flat
// background, unstopped pixels hold exactly the samples of a render without it, and merge
// refuses adaptive checkpoints.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "gpu_fixture.h"
#include "render/checkpoint.h"
#include "render/render_job.h"

namespace ot {
namespace {

std::filesystem::path temp(const std::string& name) { return std::filesystem::temp_directory_path() / name; }

RenderJob small_job(const std::string& out, int spp, std::uint32_t seed = 0) {
  test::gl();  // the job makes its own context; the fixture's stays current afterwards
  RenderJob job;
  job.scene = std::string(OCTRACE_SCENE_DIR) + "/cornell-bunny.json";
  job.out = temp(out);
  job.width = 40;
  job.height = 30;
  job.spp = spp;
  job.seed = seed;
  job.tile = 16;
  return job;
}

TEST(RenderJob, InterruptedThenResumedEqualsUninterrupted) {
  std::atomic<bool> never{false}, stop{false};
  RenderReport whole = run_render_job(small_job("whole.pfm", 6), never, nullptr);
  EXPECT_FALSE(whole.interrupted);
  EXPECT_EQ(whole.spp, 6);

  // Passes grow (1, 2, ... samples: render/pass_plan.h). A stop within the second pass takes
  // it back and one after it keeps it: either way the image and checkpoint written are
  // those of a render of the samples kept.
  RenderJob part = small_job("part.pfm", 6);
  RenderReport first = run_render_job(part, stop, [&](double done, int, double, std::uint64_t) { stop = done > 1.0; });
  EXPECT_TRUE(first.interrupted);
  EXPECT_TRUE(first.spp == 1 || first.spp == 3) << first.spp;
  ASSERT_TRUE(std::filesystem::exists(temp("part.pfm")));  // the image so far
  Checkpoint partial = read_checkpoint(temp("part.pfm.ckpt"));
  EXPECT_EQ(partial.spp, static_cast<std::uint32_t>(first.spp));
  run_render_job(small_job("kept.pfm", first.spp), never, nullptr);
  Checkpoint kept = read_checkpoint(temp("kept.pfm.ckpt"));
  EXPECT_EQ(partial.accum, kept.accum);
  EXPECT_EQ(partial.rays, kept.rays);
  EXPECT_EQ(read_pfm(temp("part.pfm")).pixels, read_pfm(temp("kept.pfm")).pixels);

  RenderJob resume = small_job("resumed.pfm", 6);
  resume.resume = temp("part.pfm.ckpt");
  RenderReport second = run_render_job(resume, never, nullptr);
  EXPECT_EQ(second.spp, 6);
  Checkpoint a = read_checkpoint(temp("whole.pfm.ckpt")), b = read_checkpoint(temp("resumed.pfm.ckpt"));
  EXPECT_EQ(a.accum, b.accum);
  EXPECT_EQ(a.rays, b.rays);
  EXPECT_EQ(read_pfm(temp("whole.pfm")).pixels, read_pfm(temp("resumed.pfm")).pixels);
}

TEST(RenderJob, ResumeRefusesAnotherRender) {
  std::atomic<bool> never{false};
  run_render_job(small_job("base.pfm", 1), never, nullptr);
  RenderJob other_seed = small_job("x.pfm", 3, 5);
  other_seed.resume = temp("base.pfm.ckpt");
  EXPECT_THROW(run_render_job(other_seed, never, nullptr), Error);
  RenderJob other_size = small_job("x.pfm", 3);
  other_size.width = 41;
  other_size.resume = temp("base.pfm.ckpt");
  EXPECT_THROW(run_render_job(other_size, never, nullptr), Error);
}

TEST(RenderJob, MergedSeedsAreTheImageOfAllSamples) {
  std::atomic<bool> never{false};
  run_render_job(small_job("s1.pfm", 2, 1), never, nullptr);
  run_render_job(small_job("s2.pfm", 4, 2), never, nullptr);
  Checkpoint a = read_checkpoint(temp("s1.pfm.ckpt")), b = read_checkpoint(temp("s2.pfm.ckpt"));
  Checkpoint m = merge_checkpoints({a, b}, {"s1", "s2"});
  EXPECT_EQ(m.spp, 6u);
  Image ia = a.image(), ib = b.image(), im = m.image();
  for (std::size_t i = 0; i < im.pixels.size(); ++i) {
    vec3 expect = (2.0f * ia.pixels[i] + 4.0f * ib.pixels[i]) / 6.0f;
    EXPECT_NEAR(im.pixels[i].x, expect.x, 1e-5f * (1.0f + expect.x));
  }
}

// Sample indices 0..2 and 3..7 of one sequence, rendered apart and merged, are the render
// of 0..7 up to the order of the float additions; the merge is one range again.
TEST(RenderJob, ShardsOfOneSequenceMergeIntoTheSingleRender) {
  std::atomic<bool> never{false};
  run_render_job(small_job("all.pfm", 8), never, nullptr);
  RenderJob lo = small_job("lo.pfm", 3), hi = small_job("hi.pfm", 5);
  hi.first_sample = 3;
  run_render_job(lo, never, nullptr);
  run_render_job(hi, never, nullptr);
  Checkpoint all = read_checkpoint(temp("all.pfm.ckpt"));
  Checkpoint m =
      merge_checkpoints({read_checkpoint(temp("hi.pfm.ckpt")), read_checkpoint(temp("lo.pfm.ckpt"))}, {"hi", "lo"});
  EXPECT_EQ(m.ranges, all.ranges);
  EXPECT_EQ(m.spp, 8u);
  EXPECT_EQ(m.rays, all.rays);
  Image a = all.image(), b = m.image();
  for (std::size_t i = 0; i < a.pixels.size(); ++i) {
    for (int c = 0; c < 3; ++c) ASSERT_NEAR(b.pixels[i][c], a.pixels[i][c], 1e-5f * std::max(1e-3f, a.pixels[i][c]));
  }
  // Joined into one range from sample 0, the merge resumes like the single render.
  write_checkpoint(temp("joined.ckpt"), m);
  RenderJob more = small_job("more.pfm", 10);
  more.resume = temp("joined.ckpt");
  EXPECT_EQ(run_render_job(more, never, nullptr).spp, 10);
  // The shards are different samples: the image of 3..7 is not that of 0..4.
  RenderJob first5 = small_job("first5.pfm", 5);
  run_render_job(first5, never, nullptr);
  EXPECT_NE(read_checkpoint(temp("first5.pfm.ckpt")).accum, read_checkpoint(temp("hi.pfm.ckpt")).accum);
  // Overlapping shards are refused.
  RenderJob mid = small_job("mid.pfm", 2);
  mid.first_sample = 2;
  run_render_job(mid, never, nullptr);
  EXPECT_THROW(
      merge_checkpoints({read_checkpoint(temp("lo.pfm.ckpt")), read_checkpoint(temp("mid.pfm.ckpt"))}, {"lo", "mid"}),
      Error);
}

TEST(RenderJob, AShardResumesBitForBitAndOnlyAsItself) {
  std::atomic<bool> never{false}, stop{false};
  RenderJob whole = small_job("shard-whole.pfm", 5);
  whole.first_sample = 100;
  run_render_job(whole, never, nullptr);
  RenderJob part = whole;
  part.out = temp("shard-part.pfm");
  run_render_job(part, stop, [&](double done, int, double, std::uint64_t) { stop = done >= 2.0; });
  RenderJob resume = whole;
  resume.out = temp("shard-resumed.pfm");
  resume.resume = temp("shard-part.pfm.ckpt");
  run_render_job(resume, never, nullptr);
  EXPECT_EQ(read_checkpoint(temp("shard-whole.pfm.ckpt")).accum, read_checkpoint(temp("shard-resumed.pfm.ckpt")).accum);
  RenderJob other_first = resume, other_sampler = resume;
  other_first.first_sample = 0;
  other_sampler.sampler = SamplerKind::Independent;
  EXPECT_THROW(run_render_job(other_first, never, nullptr), Error);
  EXPECT_THROW(run_render_job(other_sampler, never, nullptr), Error);
}

// A plane of known albedo at distance 2 straight ahead fills the view, a sphere of another
// albedo sits in the middle: the AOVs are exact in the plane's pixels and the sphere's.
TEST(RenderJob, AovLayersHoldTheFirstHitsAlbedoNormalAndDepth) {
  const std::filesystem::path scene = temp("aov-scene.json");
  std::ofstream(scene) << R"({"camera": {"position": [0, 0, 2], "look_at": [0, 0, 0], "fov_y": 30},
    "render": {"width": 24, "height": 16, "max_depth": 1},
    "background": [1, 1, 1],
    "materials": {"plane": {"albedo": [0.2, 0.4, 0.6]}, "ball": {"type": "mirror", "albedo": [0.9, 0.5, 0.1]}},
    "objects": [{"type": "quad", "origin": [-5, -5, 0], "edge_u": [10, 0, 0], "edge_v": [0, 10, 0], "material": "plane"},
                {"type": "sphere", "center": [0, 0, 0.5], "radius": 0.1, "material": "ball"}]})";
  std::atomic<bool> never{false};
  RenderJob job = small_job("aov.exr", 2);
  job.scene = scene;
  job.width = 24;
  job.height = 16;
  job.aovs = {Aov::Albedo, Aov::Normal, Aov::Depth};
  run_render_job(job, never, nullptr);
  const Image albedo = read_exr(job.out, "albedo", "RGB"), normal = read_exr(job.out, "normal", "XYZ"),
              depth = read_exr(job.out, "depth", "Z");
  EXPECT_EQ(read_exr(job.out).pixels, read_checkpoint(temp("aov.exr.ckpt")).image().pixels);
  for (vec3 a : {albedo.at(0, 0), albedo.at(23, 15), albedo.at(2, 14)}) {
    EXPECT_NEAR(a.x, 0.2f, 1e-6f);
    EXPECT_NEAR(a.y, 0.4f, 1e-6f);
    EXPECT_NEAR(a.z, 0.6f, 1e-6f);
  }
  EXPECT_NEAR(albedo.at(12, 8).x, 0.9f, 1e-6f);  // the ball fills the central pixels
  EXPECT_NEAR(albedo.at(12, 8).z, 0.1f, 1e-6f);
  EXPECT_NEAR(normal.at(0, 0).z, 1.0f, 1e-6f);
  EXPECT_NEAR(normal.at(0, 0).x, 0.0f, 1e-6f);
  EXPECT_NEAR(depth.at(0, 0).x, 2.0f, 1e-5f);  // along the view axis: the same in every plane pixel
  EXPECT_NEAR(depth.at(23, 0).x, 2.0f, 1e-5f);
  EXPECT_LT(depth.at(12, 8).x, 1.5f);  // the ball is nearer
  EXPECT_EQ(depth.at(12, 8).y, 0.0f);  // depth keeps one channel

  // Beside a PFM: NAME.albedo.pfm and so on, the same values.
  RenderJob pfm = job;
  pfm.out = temp("aov.pfm");
  run_render_job(pfm, never, nullptr);
  EXPECT_EQ(read_pfm(temp("aov.albedo.pfm")).pixels, albedo.pixels);
  EXPECT_EQ(read_pfm(temp("aov.normal.pfm")).pixels, normal.pixels);
  EXPECT_EQ(read_pfm(temp("aov.depth.pfm")).at(3, 3).x, depth.at(3, 3).x);
}

TEST(RenderJob, StatisticsFileHasEveryField) {
  std::atomic<bool> never{false};
  RenderJob job = small_job("stats.png", 2);
  job.stats = temp("stats.json");
  job.accel = AccelKind::Bvh;
  run_render_job(job, never, nullptr);
  nlohmann::json j = nlohmann::json::parse(std::ifstream(temp("stats.json")));
  for (const char* key :
       {"seconds", "setup_seconds", "spp", "width", "height", "rays", "rays_hit", "rays_per_second", "accel",
        "triangles", "spheres", "build_seconds", "gpu_bytes", "renderer", "bad_samples", "sampler", "first_sample"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["accel"], "bvh");
  EXPECT_EQ(j["sampler"], "sobol");
  EXPECT_EQ(j["spp"], 2);
  EXPECT_EQ(j["triangles"], 348);
  EXPECT_GT(j["rays_hit"].get<double>(), 0.0);
  EXPECT_LE(j["rays_hit"].get<double>(), j["rays"].get<double>());
  EXPECT_NEAR(j["rays_per_second"].get<double>(), j["rays_hit"].get<double>() / j["seconds"].get<double>(), 1.0);
}

TEST(RenderJob, StoppedBeforeTheFirstSampleWritesNothing) {
  std::atomic<bool> stopped{true};
  RenderJob job = small_job("early.png", 4);
  std::ofstream(job.out) << "an earlier image";
  RenderReport r = run_render_job(job, stopped, nullptr);
  EXPECT_TRUE(r.interrupted);
  EXPECT_FALSE(r.wrote_outputs);
  EXPECT_EQ(std::filesystem::file_size(job.out), std::string("an earlier image").size());
  EXPECT_FALSE(std::filesystem::exists(temp("early.png.ckpt")));
}

TEST(RenderJob, ResumeRefusesAMergedCheckpoint) {
  std::atomic<bool> never{false};
  run_render_job(small_job("p1.pfm", 1, 1), never, nullptr);
  run_render_job(small_job("p2.pfm", 1, 2), never, nullptr);
  write_checkpoint(
      temp("p12.ckpt"),
      merge_checkpoints({read_checkpoint(temp("p1.pfm.ckpt")), read_checkpoint(temp("p2.pfm.ckpt"))}, {"p1", "p2"}));
  RenderJob resume = small_job("p3.pfm", 4, 1);
  resume.resume = temp("p12.ckpt");
  try {
    run_render_job(resume, never, nullptr);
    ADD_FAILURE() << "resumed a merge";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("holds 2 sample ranges"), std::string::npos) << e.what();
  }
}

// The error a job throws (empty if none).
std::string job_error(const RenderJob& job) {
  std::atomic<bool> never{false};
  try {
    run_render_job(job, never, nullptr);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(RenderJob, OutputsThatCannotBeWrittenOrClashAreRefused) {
  RenderJob proc = small_job("x.png", 1);
  proc.out = "/proc/octrace-test.png";  // a folder that takes no new file, even for root
  EXPECT_NE(job_error(proc).find("cannot create files in /proc"), std::string::npos) << job_error(proc);
  RenderJob folder = small_job("x.png", 1);
  folder.checkpoint = std::filesystem::temp_directory_path();
  EXPECT_NE(job_error(folder).find("is a folder"), std::string::npos) << job_error(folder);

  RenderJob same = small_job("clash.png", 1);
  same.stats = same.out;
  EXPECT_NE(job_error(same).find("(--stats) is also the --out file"), std::string::npos) << job_error(same);
  RenderJob ckpt = small_job("clash.png", 1);
  ckpt.checkpoint = temp("./clash.png");
  EXPECT_NE(job_error(ckpt).find("(--checkpoint) is also the --out file"), std::string::npos) << job_error(ckpt);

  const std::filesystem::path scene = temp("clash-scene.json");
  std::filesystem::copy_file(small_job("x.png", 1).scene, scene, std::filesystem::copy_options::overwrite_existing);
  const auto size = std::filesystem::file_size(scene);
  RenderJob over_scene = small_job("clash2.png", 1);
  over_scene.scene = scene;
  over_scene.stats = scene;
  EXPECT_NE(job_error(over_scene).find("(--stats) is also the scene file"), std::string::npos);
  EXPECT_EQ(std::filesystem::file_size(scene), size);

  std::atomic<bool> never{false};
  run_render_job(small_job("r.pfm", 1), never, nullptr);
  RenderJob out_on_resume = small_job("r2.pfm", 2);
  out_on_resume.resume = temp("r.pfm.ckpt");
  out_on_resume.stats = temp("r.pfm.ckpt");
  EXPECT_NE(job_error(out_on_resume).find("is also the checkpoint resumed from"), std::string::npos);
  RenderJob in_place = small_job("r.pfm", 2);  // continuing a checkpoint where it lies is fine
  in_place.resume = temp("r.pfm.ckpt");
  EXPECT_EQ(job_error(in_place), "");
  EXPECT_EQ(read_checkpoint(temp("r.pfm.ckpt")).spp, 2u);
}

TEST(RenderJob, BadInputIsAnError) {
  std::atomic<bool> never{false};
  RenderJob bad_ext = small_job("out.bmp", 1);
  EXPECT_THROW(run_render_job(bad_ext, never, nullptr), Error);
  RenderJob missing = small_job("out.png", 1);
  missing.scene = "/nonexistent.json";
  EXPECT_THROW(run_render_job(missing, never, nullptr), Error);
  RenderJob huge = small_job("out.png", 1);
  huge.width = huge.height = 30000;
  EXPECT_NE(job_error(huge).find("cornell-bunny.json: render.width x render.height"), std::string::npos)
      << job_error(huge);
}

RenderJob adaptive_job(const std::string& out, int spp, float threshold, int min_spp) {
  RenderJob job = small_job(out, spp);
  job.noise_threshold = threshold;
  job.min_spp = min_spp;
  return job;
}

TEST(RenderJob, AdaptiveIsDeterministicAndTheSameUnderEitherDispatch) {
  std::atomic<bool> never{false};
  RenderReport a = run_render_job(adaptive_job("ad-a.pfm", 64, 0.05f, 16), never, nullptr);
  run_render_job(adaptive_job("ad-b.pfm", 64, 0.05f, 16), never, nullptr);
  RenderJob mask = adaptive_job("ad-mask.pfm", 64, 0.05f, 16);
  mask.adaptive_dispatch = AdaptiveDispatch::Mask;
  run_render_job(mask, never, nullptr);
  const Checkpoint ca = read_checkpoint(temp("ad-a.pfm.ckpt"));
  EXPECT_TRUE(ca.adaptive());
  EXPECT_EQ(ca.min_spp, 16u);
  EXPECT_GT(a.pixels_converged, 0u);  // the threshold stops some pixels early, not all
  EXPECT_LT(a.samples_total, 64u * 40u * 30u);
  EXPECT_GT(a.samples_total, 16u * 40u * 30u);
  for (const char* other : {"ad-b.pfm.ckpt", "ad-mask.pfm.ckpt"}) {
    const Checkpoint c = read_checkpoint(temp(other));
    EXPECT_EQ(c.accum, ca.accum) << other;
    EXPECT_EQ(c.half, ca.half) << other;
    EXPECT_EQ(c.converged, ca.converged) << other;
    EXPECT_EQ(c.rays, ca.rays) << other;
  }
}

TEST(RenderJob, AdaptiveResumesBitForBit) {
  std::atomic<bool> never{false};
  run_render_job(adaptive_job("ad-whole.pfm", 56, 0.05f, 16), never, nullptr);
  // Stopped before the first test, and between two tests (after 16 and 32). Passes end at
  // the tests, so wherever the stop lands (within a pass of several tiles, which is taken
  // back, or after a pass of one) the checkpoint lies between the same two tests.
  for (int at : {9, 24}) {
    std::atomic<bool> stop{false};
    const std::string part = "ad-part" + std::to_string(at) + ".pfm";
    run_render_job(adaptive_job(part, 56, 0.05f, 16), stop,
                   [&](double done, int, double, std::uint64_t) { stop = done >= at; });
    const std::uint32_t spp = read_checkpoint(temp(part + ".ckpt")).spp;
    EXPECT_GT(spp, at == 9 ? 0u : 16u);
    EXPECT_LT(spp, at == 9 ? 16u : 32u);
    RenderJob resume = adaptive_job("ad-resumed.pfm", 56, 0.05f, 16);
    resume.resume = temp(part + ".ckpt");
    run_render_job(resume, never, nullptr);
    const Checkpoint a = read_checkpoint(temp("ad-whole.pfm.ckpt")), b = read_checkpoint(temp("ad-resumed.pfm.ckpt"));
    EXPECT_EQ(a.accum, b.accum) << at;
    EXPECT_EQ(a.half, b.half) << at;
    EXPECT_EQ(a.converged, b.converged) << at;
    EXPECT_EQ(a.rays, b.rays) << at;
    EXPECT_EQ(read_pfm(temp("ad-whole.pfm")).pixels, read_pfm(temp("ad-resumed.pfm")).pixels) << at;
  }
  // Resumed with other settings: refused, saying which.
  RenderJob other = adaptive_job("ad-x.pfm", 56, 0.1f, 16);
  other.resume = temp("ad-part24.pfm.ckpt");
  EXPECT_NE(job_error(other).find("noise threshold 0.05, not 0.1"), std::string::npos) << job_error(other);
  RenderJob plain = small_job("ad-y.pfm", 56);
  plain.resume = temp("ad-part24.pfm.ckpt");
  EXPECT_NE(job_error(plain).find("noise threshold 0.05, not 0"), std::string::npos) << job_error(plain);
}

// A constant background gives every sample the same value: every pixel converges at the
// first test, and the render stops there.
TEST(RenderJob, AFlatImageStopsAtTheMinimum) {
  const std::filesystem::path scene = temp("ad-flat.json");
  std::ofstream(scene) << R"({"camera": {"position": [0, 0, 2], "look_at": [0, 0, 0]},
    "background": [0.5, 0.25, 1], "objects": []})";
  std::atomic<bool> never{false};
  RenderJob job = adaptive_job("ad-flat.pfm", 200, 0.01f, 24);
  job.scene = scene;
  job.stats = temp("ad-flat.json.stats");
  RenderReport r = run_render_job(job, never, nullptr);
  EXPECT_FALSE(r.interrupted);
  EXPECT_EQ(r.spp, 24);
  EXPECT_EQ(r.samples_total, 24u * 40u * 30u);
  EXPECT_EQ(r.pixels_converged, 40u * 30u);
  nlohmann::json j = nlohmann::json::parse(std::ifstream(job.stats));
  EXPECT_EQ(j["samples_total"], 24 * 40 * 30);
  EXPECT_EQ(j["pixels_converged"], 40 * 30);
  EXPECT_EQ(j["min_spp"], 24);
  // The default minimum is Cycles': 16 / 0.01^0.3, rounded up.
  job.min_spp.reset();
  EXPECT_EQ(run_render_job(job, never, nullptr).samples_total, 64u * 40u * 30u);
}

// A bright sphere before a black background: pixels its edge crosses are noisy and take
// more samples; the background far from it converges at the minimum.
TEST(RenderJob, TheNoisyEdgeOfALightTakesMoreSamplesThanTheFlatBackground) {
  const std::filesystem::path scene = temp("ad-light.json");
  std::ofstream(scene) << R"({"camera": {"position": [0, 0, 4], "look_at": [0, 0, 0], "fov_y": 40},
    "materials": {"lamp": {"albedo": [0, 0, 0], "emission": [20, 20, 20]}},
    "objects": [{"type": "sphere", "center": [0, 0, 0], "radius": 0.5, "material": "lamp"}]})";
  std::atomic<bool> never{false};
  RenderJob job = adaptive_job("ad-light.pfm", 128, 0.01f, 16);
  job.scene = scene;
  job.width = job.height = 32;
  run_render_job(job, never, nullptr);
  const Checkpoint c = read_checkpoint(temp("ad-light.pfm.ckpt"));
  float border = 0.0f, most = 0.0f;
  for (int y = 0; y < 32; ++y) {
    for (int x = 0; x < 32; ++x) {
      const float n = c.accum[static_cast<std::size_t>(y * 32 + x)].w;
      most = std::max(most, n);
      if (x < 4 || y < 4 || x >= 28 || y >= 28) border = std::max(border, n);
    }
  }
  EXPECT_EQ(border, 16.0f);  // far from the sphere: black, every sample alike
  EXPECT_GT(most, 64.0f);    // its edge is far from converged at the minimum
}

// One test (after 16 passes) and 8 passes after it: a pixel took those 8 exactly when it
// or one of its 8 neighbours had not converged.
TEST(RenderJob, AdaptiveTracesThePixelsNearUnconvergedOnes) {
  std::atomic<bool> never{false};
  run_render_job(adaptive_job("ad-dilate.pfm", 24, 0.02f, 16), never, nullptr);
  const Checkpoint c = read_checkpoint(temp("ad-dilate.pfm.ckpt"));
  const int w = 40, h = 30;
  int active = 0, stopped = 0;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      bool open = false;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int nx = x + dx, ny = y + dy;
          if (nx >= 0 && ny >= 0 && nx < w && ny < h) open = open || c.converged[std::size_t(ny * w + nx)] == 0;
        }
      const float n = c.accum[std::size_t(y * w + x)].w;
      ASSERT_EQ(n, open ? 24.0f : 16.0f) << x << ", " << y;
      (open ? active : stopped) += 1;
    }
  }
  EXPECT_GT(active, 0);
  EXPECT_GT(stopped, 0);
}

// Pixels an adaptive render never stopped hold exactly the sums of a render without it;
// before the first test an adaptive render's image is the plain one; threshold 0 is off.
TEST(RenderJob, AdaptivePixelsThatNeverStoppedMatchThePlainRender) {
  std::atomic<bool> never{false};
  run_render_job(small_job("ad-plain.pfm", 40), never, nullptr);
  run_render_job(adaptive_job("ad-fine.pfm", 40, 0.0005f, 8), never, nullptr);
  run_render_job(adaptive_job("ad-late.pfm", 40, 0.05f, 40), never, nullptr);
  RenderJob off = small_job("ad-off.pfm", 40);
  off.noise_threshold = 0.0f;
  run_render_job(off, never, nullptr);
  const Checkpoint plain = read_checkpoint(temp("ad-plain.pfm.ckpt")), fine = read_checkpoint(temp("ad-fine.pfm.ckpt"));
  std::size_t full = 0;
  for (std::size_t i = 0; i < plain.accum.size(); ++i) {
    if (fine.accum[i].w != 40.0f) continue;
    ++full;
    ASSERT_EQ(fine.accum[i], plain.accum[i]) << i;
  }
  EXPECT_GT(full, plain.accum.size() / 2);
  EXPECT_EQ(read_checkpoint(temp("ad-late.pfm.ckpt")).accum, plain.accum);
  const Checkpoint o = read_checkpoint(temp("ad-off.pfm.ckpt"));
  EXPECT_FALSE(o.adaptive());
  EXPECT_EQ(o.accum, plain.accum);
  EXPECT_EQ(read_pfm(temp("ad-off.pfm")).pixels, read_pfm(temp("ad-plain.pfm")).pixels);
}

TEST(RenderJob, MergeRefusesAdaptiveCheckpoints) {
  std::atomic<bool> never{false};
  run_render_job(adaptive_job("ad-m1.pfm", 16, 0.05f, 8), never, nullptr);
  run_render_job(small_job("ad-m2.pfm", 4, 3), never, nullptr);
  try {
    merge_checkpoints({read_checkpoint(temp("ad-m2.pfm.ckpt")), read_checkpoint(temp("ad-m1.pfm.ckpt"))}, {"m2", "m1"});
    ADD_FAILURE() << "merged an adaptive checkpoint";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("m1: was rendered with adaptive sampling (noise threshold 0.05)"),
              std::string::npos)
        << e.what();
  }
}

TEST(RenderJob, BadAdaptiveSettingsAreErrors) {
  EXPECT_NE(job_error(adaptive_job("x.png", 8, -1.0f, 0)).find("--noise-threshold"), std::string::npos);
  EXPECT_NE(job_error(adaptive_job("x.png", 8, std::nanf(""), 0)).find("--noise-threshold"), std::string::npos);
  EXPECT_NE(
      job_error(adaptive_job("x.png", 8, 0.1f, 9)).find("--min-spp: minimum of 9 spp is more than the render's 8"),
      std::string::npos);
  EXPECT_NE(job_error(adaptive_job("x.png", 8, 0.0f, 4)).find("--min-spp: applies to adaptive sampling only"),
            std::string::npos);
}

}  // namespace
}  // namespace ot
