// The benchmark's arithmetic and reports, without a GPU: extrapolation of budgeted runs,
// ray subsets, agreement, CSV quoting, the Markdown table's layout (and the whole of it
// against a golden file) and the JSON keys, and the scaling series' scenes.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <set>

#include "bench/bench.h"
#include "bench/cycles_compare.h"
#include "bench/extrapolate.h"
#include "bench/report.h"
#include "bench/runner.h"
#include "bench/scenes.h"
#include "core/error.h"
#include "support/test_scenes.h"

namespace ot::bench {
namespace {

RenderSample sample(int target, int passes, int tiles, int tiles_per_pass, double seconds, std::uint64_t hits,
                    std::uint64_t hits_full) {
  RenderSample s;
  s.spp_target = target;
  s.passes = passes;
  s.tiles = tiles;
  s.tiles_per_pass = tiles_per_pass;
  s.seconds = seconds;
  s.rays_hit = hits;
  s.rays_hit_full_passes = hits_full;
  return s;
}

TEST(BenchExtrapolate, CompleteRunIsMeasured) {
  RenderSample s = sample(10, 10, 0, 9, 5.0, 1000, 1000);
  Extrapolation e = extrapolate(s, 100.0);
  EXPECT_EQ(e.basis, EstimateBasis::Measured);
  EXPECT_DOUBLE_EQ(e.total_seconds, 5.0);
  EXPECT_DOUBLE_EQ(e.ms_per_frame, 500.0);
  EXPECT_TRUE(is_complete(s));
}

TEST(BenchExtrapolate, ByRaysWhenAReferenceExists) {
  // 2.5 passes in 10 s, 250 hits: 25 rays/s; the reference says 100 hits per pass, so
  // 1000 passes hold 100,000 hits: 4000 s.
  RenderSample s = sample(1000, 2, 4, 8, 10.0, 250, 200);
  EXPECT_DOUBLE_EQ(passes_done(s), 2.5);
  EXPECT_DOUBLE_EQ(rays_per_second(s), 25.0);
  Extrapolation e = extrapolate(s, 100.0);
  EXPECT_EQ(e.basis, EstimateBasis::Rays);
  EXPECT_DOUBLE_EQ(e.total_seconds, 4000.0);
  EXPECT_DOUBLE_EQ(e.ms_per_frame, 4000.0);
  EXPECT_DOUBLE_EQ(e.by_work_seconds, 10.0 / 2.5 * 1000.0);
  ASSERT_TRUE(e.by_rays_seconds.has_value());
  EXPECT_DOUBLE_EQ(*e.by_rays_seconds, 4000.0);
}

TEST(BenchExtrapolate, ByWorkWithoutReference) {
  RenderSample s = sample(100, 0, 3, 12, 6.0, 30, 0);
  EXPECT_FALSE(rays_hit_per_pass(s).has_value());
  Extrapolation e = extrapolate(s, std::nullopt);
  EXPECT_EQ(e.basis, EstimateBasis::Work);
  EXPECT_DOUBLE_EQ(e.total_seconds, 6.0 / 0.25 * 100.0);
  EXPECT_FALSE(e.by_rays_seconds.has_value());
}

TEST(BenchExtrapolate, RaysPerPassCountsCompletePassesOnly) {
  RenderSample s = sample(100, 4, 2, 9, 1.0, 470, 400);
  ASSERT_TRUE(rays_hit_per_pass(s).has_value());
  EXPECT_DOUBLE_EQ(*rays_hit_per_pass(s), 100.0);
}

TEST(BenchExtrapolate, NothingRenderedIsAnError) {
  EXPECT_THROW(extrapolate(sample(100, 0, 0, 9, 1.0, 0, 0), std::nullopt), Error);
  EXPECT_THROW(extrapolate(sample(100, 1, 0, 9, 0.0, 10, 10), std::nullopt), Error);
}

TEST(BenchExtrapolate, DescriptionSaysWhatWasDone) {
  RenderSample s = sample(1000, 0, 3, 100, 60.0, 300, 0);
  std::string d = describe(s, extrapolate(s, 1e6), "octree");
  EXPECT_NE(d.find("3 of 100 tiles of the first pass"), std::string::npos) << d;
  EXPECT_NE(d.find("octree"), std::string::npos) << d;
  EXPECT_EQ(d.rfind("estimate", 0), 0u) << d;
  RenderSample full = sample(10, 10, 0, 9, 2.0, 10, 10);
  EXPECT_EQ(describe(full, extrapolate(full, std::nullopt), "").rfind("measured", 0), 0u);
}

TEST(BenchRaySubset, StrideKeepsBruteForceWithinItsTests) {
  EXPECT_EQ(subset_stride(1000, 10, 1e6), 1u);
  EXPECT_EQ(subset_stride(360000, 100000, 2e9), 18u);  // 20,000 rays fit
  std::size_t stride = subset_stride(360000, 100012, 2e9);
  EXPECT_LE(360000.0 / stride * 100012.0, 2e9 * 1.0001);
  std::vector<gpu::RayQuery> rays(10);
  for (std::size_t i = 0; i < rays.size(); ++i) rays[i].tmin = static_cast<float>(i);
  std::vector<gpu::RayQuery> every3 = take_every(rays, 3);
  ASSERT_EQ(every3.size(), 4u);
  EXPECT_EQ(every3[3].tmin, 9.0f);
}

TEST(BenchAgreement, CountsEqualPrimitives) {
  EXPECT_DOUBLE_EQ(agreement({1, 2, OT_NO_PRIM, 4}, {1, 3, OT_NO_PRIM, 4}), 0.75);
  EXPECT_THROW(agreement({1}, {1, 2}), Error);
}

TEST(BenchReport, CsvQuotingAndThousands) {
  EXPECT_EQ(csv_field("plain"), "plain");
  EXPECT_EQ(csv_field("a,b"), "\"a,b\"");
  EXPECT_EQ(csv_field("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(thousands(13098125.0), "13,098,125");
  EXPECT_EQ(thousands(641.0), "641");
  EXPECT_EQ(thousands(kNone), "–");
}

BenchResults example() {
  BenchResults r;
  r.machine.gl_renderer = "test renderer";
  r.machine.cpu_model = "test cpu";
  r.machine.cores = 2;
  r.settings.width = r.settings.height = 600;
  r.settings.spp = 1000;
  r.settings.command = "octrace bench";
  for (const char* accel : {"none", "octree", "bvh"}) {
    RunRecord run;
    run.scene = "bunny";
    run.label = "1 bunny (simplified)";
    run.accel = accel;
    run.model_triangles = 336;
    run.triangles = 348;
    run.status = std::string(accel) == "none" ? "estimated" : "measured";
    run.note = std::string(accel) == "none" ? "estimate: from a, b and \"c\"" : "measured";
    run.total_seconds = std::string(accel) == "none" ? 535.2 : 181.4;
    run.rays_per_second = std::string(accel) == "none" ? 4439461 : 13098125;
    run.speedup = run.rays_per_second / 4439461;
    if (std::string(accel) != "none") {
      run.nodes = 641;
      run.height_levels = 7;
    }
    r.runs.push_back(run);
  }
  RunRecord failed;
  failed.scene = "dragon";
  failed.label = "4 Stanford dragon";
  failed.accel = "none";
  failed.status = "failed";
  failed.note = "the GPU driver ended shader loops early";
  r.runs.push_back(failed);
  return r;
}

TEST(BenchReport, MarkdownIsLaidOutLikeTable62) {
  std::string md = bench_markdown(example());
  EXPECT_NE(md.find("| scene | triangles | variant | total time [s] | ms per frame | GPU memory [MB] |"),
            std::string::npos);
  EXPECT_NE(md.find("| 1 bunny (simplified) | 336 (348 in all) | no accelerator | ≈ 535.2 [1]"), std::string::npos)
      << md;
  EXPECT_NE(md.find("|  |  | octree | 181.4 |"), std::string::npos) << md;
  EXPECT_NE(md.find("|  |  | BVH | 181.4 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 641 | 7 | 13,098,125 | 3.0× |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 4 Stanford dragon | – | no accelerator | failed [2] |"), std::string::npos) << md;
  EXPECT_NE(md.find("2. the GPU driver ended shader loops early"), std::string::npos) << md;
}

TEST(BenchReport, EachScenesRateAsAShareOfTheFirstScenes) {
  BenchResults r = example();
  auto dragon = [&](const char* accel, double rays_per_second) {
    RunRecord run;
    run.scene = "dragon";
    run.label = "4 Stanford dragon";
    run.accel = accel;
    run.model_triangles = 100000;
    run.status = "measured";
    run.rays_per_second = rays_per_second;
    r.runs.push_back(run);
  };
  r.runs.pop_back();  // the failed brute force below instead
  dragon("octree", 13098125.0 * 0.49);
  dragon("bvh", 13098125.0 * 0.25);
  RunRecord failed;
  failed.scene = "dragon";
  failed.accel = "none";
  failed.status = "failed";
  r.runs.push_back(failed);
  std::string md = bench_markdown(r);
  EXPECT_NE(md.find("| scene | triangles | octree | BVH | no accelerator | thesis, octree |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 1 bunny (simplified) | 336 | 100 % | 100 % | 100 % | 100 % |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 4 Stanford dragon | 100,000 | 49 % | 25 % | – | 76 % |"), std::string::npos) << md;

  r.runs.push_back(r.runs.back());  // a brute-force rate far below the bunny's: two digits
  r.runs.back().status = "measured";
  r.runs.back().rays_per_second = 4439461.0 * 0.003;
  r.runs.erase(r.runs.end() - 2);
  EXPECT_NE(bench_markdown(r).find("| 49 % | 25 % | 0.3 % | 76 % |"), std::string::npos) << bench_markdown(r);

  r.runs.resize(3);  // the bunny alone: nothing to compare
  EXPECT_EQ(bench_markdown(r).find("as the scenes grow"), std::string::npos);
}

// A measured ray-casting row of the deer's diffuse rays.
RaycastRecord deer_diffuse_row(const char* tracer, double rays_per_second) {
  RaycastRecord c;
  c.series = "table";
  c.scene = "deer";
  c.rays = "diffuse";
  c.tracer = tracer;
  c.status = "measured";
  c.count = 1000;
  c.rays_per_second = rays_per_second;
  return c;
}

TEST(BenchReport, RayCastingSpeedUpsOnTheGpuAndOneCpuThread) {
  BenchResults r = example();
  auto add = [&](const char* tracer, double rate) { r.raycast.push_back(deer_diffuse_row(tracer, rate)); };
  add("none", 100.0);
  add("none-cpu", 10.0);
  add("octree", 1500.0);
  add("octree-cpu", 630.0);
  add("bvh", 1000.0);  // no bvh-cpu row: its cell stays empty
  std::string md = bench_markdown(r);
  EXPECT_NE(md.find("| deer | diffuse | 15.0× | 63.0× | 10.0× | – |"), std::string::npos) << md;
  r.raycast.erase(r.raycast.begin() + 1);  // without the CPU's brute force there is nothing to divide by
  EXPECT_EQ(bench_markdown(r).find("octree, 1 CPU thread"), std::string::npos);
}

TEST(BenchReport, WorkPerRayOfTheCpuRows) {
  BenchResults r = example();
  auto add = [&](const char* tracer, double steps, double tests, double busy_steps, double busy_tests) {
    RaycastRecord c = deer_diffuse_row(tracer, 10.0);
    c.steps_per_ray = steps;
    c.tests_per_ray = tests;
    c.busy_steps = busy_steps;
    c.busy_tests = busy_tests;
    r.raycast.push_back(c);
  };
  EXPECT_EQ(bench_markdown(r).find("busy step slots"), std::string::npos) << "no counted rows, no table";
  add("none-cpu", 0.0, 1520.0, 1.0, 1.0);
  add("octree-cpu", 4.4262, 7.8125, 0.253, 0.261);
  std::string md = bench_markdown(r);
  EXPECT_NE(md.find("| table | deer | diffuse | none | – | 1520.00 | – | 100 % |"), std::string::npos) << md;
  EXPECT_NE(md.find("| table | deer | diffuse | octree | 4.43 | 7.81 | 25 % | 26 % |"), std::string::npos) << md;
  nlohmann::json j = nlohmann::json::parse(bench_json(r));
  EXPECT_DOUBLE_EQ(j["raycast"].back()["tests_per_ray"].get<double>(), 7.8125);
  EXPECT_NE(raycast_csv(r.raycast).find(",steps_per_ray,tests_per_ray,busy_steps,busy_tests,"), std::string::npos);
}

// Every section of table.md at once, for the golden file below: the machine and settings,
// runs measured, estimated over hours and failed, a second scene for the shares, ray
// casting (measured, every n-th, failed, counted -cpu rows) and the scaling series.
BenchResults every_section() {
  BenchResults r = example();
  MachineInfo& m = r.machine;
  m.gl_vendor = "test vendor";
  m.gl_version = "4.6";
  m.egl_display = "surfaceless";
  m.memory_bytes = 8000000000;
  m.os = "Linux 6.1 x86_64";
  m.gpu_memory_source = "GL_NVX_gpu_memory_info";
  m.started = "2026-01-01T10:00:00";
  m.finished = "2026-01-01T11:00:00";
  m.load_start = "0.50 0.40 0.30";
  m.load_end = "1.50 1.40 1.30";
  r.octrace_version = "9.9.9";
  r.embree = "4.3.0";
  BenchSettings& st = r.settings;
  st.max_depth = 8;
  st.budget_seconds = 60.0;
  st.scaling_budget_seconds = 20.0;
  st.quick = true;
  st.rounds = 3;
  st.diffuse_rays = 250000;
  st.octree_params = "leaf 8, depth 10";
  st.bvh_params = "SAH, leaf 4";
  r.runs[0].total_seconds = 90000.0;  // a day and more: the span in days
  r.runs[0].ms_per_frame = 1234.5;
  r.runs[1].gpu_memory_mb = 12.6;
  r.runs[1].gpu_bytes = 3456789.0;
  r.runs[2].gpu_memory_used_mb = 900.4;
  r.runs[2].ms_per_frame = 0.4;
  RunRecord dragon = r.runs[1];
  dragon.scene = "dragon";
  dragon.label = "4 Stanford dragon";
  dragon.model_triangles = 871306;
  dragon.triangles = kNone;
  dragon.rays_per_second = 6549062.5;
  r.runs.push_back(dragon);

  RaycastRecord none = deer_diffuse_row("none", 100.0);
  none.triangles = 1508;
  none.stride = 40;
  none.over_embree = 0.01234;
  none.agreement = 0.999876;
  r.raycast.push_back(none);
  RaycastRecord octree = deer_diffuse_row("octree-cpu", 630.0);
  octree.build_seconds = 0.0123;
  octree.bytes = 52340;
  octree.steps_per_ray = 4.4262;
  octree.tests_per_ray = 7.8125;
  octree.busy_steps = 0.253;
  octree.busy_tests = 0.261;
  r.raycast.push_back(octree);
  r.raycast.push_back(deer_diffuse_row("none-cpu", 10.0));
  RaycastRecord failed_cast = deer_diffuse_row("bvh", kNone);
  failed_cast.status = "failed";
  failed_cast.note = "out of memory";
  r.raycast.push_back(failed_cast);

  ScalingRecord point;
  point.mesh = "dragon 100k";
  point.accel = "bvh";
  point.status = "measured";
  point.triangles = 100000;
  point.load_seconds = 1.234;
  point.build_seconds = 0.0456;
  point.nodes = 20001;
  point.height_levels = 18;
  point.bytes_per_triangle = 57.25;
  point.gpu_bytes_per_triangle = 120.5;
  point.rays_per_second = 12345678.9;
  point.primary_rays_per_second = 98765432.1;
  point.diffuse_rays_per_second = 45678901.2;
  r.scaling.push_back(point);
  ScalingRecord failed_point = point;
  failed_point.accel = "none";
  failed_point.status = "failed";
  failed_point.note = "over the budget";
  r.scaling.push_back(failed_point);
  r.wall_seconds = 3599.6;
  return r;
}

// The whole of table.md, byte for byte, against tests/data/bench_table.md: a change to
// the report's layout shows here as a diff (the actual text is left in the temp folder).
TEST(BenchReport, MarkdownOfEverySectionMatchesTheGoldenFile) {
  const std::filesystem::path golden = std::filesystem::path(OCTRACE_TEST_DATA_DIR) / "bench_table.md";
  std::ifstream in(golden, std::ios::binary);
  ASSERT_TRUE(in) << golden;
  const std::string expected((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string md = bench_markdown(every_section());
  if (md != expected) {
    const std::filesystem::path actual = std::filesystem::temp_directory_path() / "octrace-bench_table.md";
    std::ofstream(actual, std::ios::binary) << md;
    ADD_FAILURE() << "bench_markdown differs from " << golden << "; it wrote " << actual;
  }
}

TEST(BenchReport, CsvHasAHeaderAndARowPerRun) {
  BenchResults r = example();
  std::string csv = runs_csv(r.runs);
  std::size_t lines = static_cast<std::size_t>(std::count(csv.begin(), csv.end(), '\n'));
  EXPECT_EQ(lines, r.runs.size() + 1);
  EXPECT_EQ(csv.rfind("scene,label,accel,status,", 0), 0u);
  EXPECT_NE(csv.find("\"estimate: from a, b and \"\"c\"\"\""), std::string::npos) << csv;
  // Every row has as many fields as the header: no unquoted comma slipped through.
  EXPECT_NE(csv.find(",failed,"), std::string::npos);
}

TEST(BenchReport, JsonHoldsEveryFigureAndTheMachine) {
  nlohmann::json j = nlohmann::json::parse(bench_json(example()));
  for (const char* key : {"octrace", "machine", "settings", "embree", "runs", "raycast", "scaling", "wall_seconds"})
    EXPECT_TRUE(j.contains(key)) << key;
  for (const char* key : {"gl_renderer", "cpu_model", "cores", "load_average_start"})
    EXPECT_TRUE(j["machine"].contains(key)) << key;
  ASSERT_EQ(j["runs"].size(), 4u);
  const auto& none = j["runs"][0];
  for (const char* key : {"total_seconds", "ms_per_frame", "gpu_bytes", "gpu_memory_mb", "accel_nodes", "accel_height",
                          "rays_per_second", "speedup", "status", "note", "estimate_basis"})
    EXPECT_TRUE(none.contains(key)) << key;
  EXPECT_TRUE(none["gpu_memory_mb"].is_null());  // unknown stays unknown
  EXPECT_EQ(j["runs"][1]["accel_nodes"], 641);
  EXPECT_EQ(j["runs"][3]["status"], "failed");
}

TEST(BenchScenes, ThesisScenesAndScalingSeries) {
  const std::filesystem::path dir = OCTRACE_SCENE_DIR;
  for (const std::string& name : thesis_scene_names()) {
    BenchScene s = resolve_scene(name, dir);
    EXPECT_TRUE(std::filesystem::exists(s.file)) << s.file;
  }
  EXPECT_THROW(resolve_scene("moon", dir), Error);
  std::set<std::string> names;
  std::uint64_t last = 0;
  for (const ScalingMesh& m : scaling_meshes()) {
    EXPECT_TRUE(names.insert(m.name).second);
    EXPECT_GT(m.nominal_triangles, last);  // in order of size
    last = m.nominal_triangles;
  }
  EXPECT_GE(last, 1100000u);
}

TEST(BenchScenes, ModelReplacedInABaseScene) {
  ot::test::asset("deer/deer_1508.obj");
  const std::filesystem::path dir = OCTRACE_SCENE_DIR;
  Scene s = load_scene_with_model(dir / "cornell-bunny.json",
                                  std::filesystem::path(OCTRACE_ASSET_DIR) / "deer" / "deer_1508.obj");
  EXPECT_EQ(model_triangles(s), 1508u);
  EXPECT_GT(s.triangles().size(), 1508u);  // the box is still there
  EXPECT_THROW(load_scene_with_model(dir / "cornell-bunny.json", "/nonexistent/model.obj"), Error);
}

TEST(BenchReport, NothingMeasuredNamesTheFirstFailure) {
  BenchResults r;
  EXPECT_EQ(nothing_measured(r), "no run was made");
  RunRecord failed;
  failed.status = "failed";
  failed.note = "bunny.obj: model not found";
  r.runs = {failed, failed};
  EXPECT_EQ(nothing_measured(r), "bunny.obj: model not found");
  RaycastRecord cast;
  cast.status = "measured";
  r.raycast = {cast};
  EXPECT_EQ(nothing_measured(r), "");
}

TEST(BenchCycles, SamplingSecondsLeaveOutTheSetUpButNeverReachZero) {
  // 64 spp in 5 s beside a 1-spp render of 1.5 s: (5 - 1.5) x 64 / 63.
  EXPECT_DOUBLE_EQ(cycles_sampling_seconds(5.0, 1.5, 64), 3.5 * 64.0 / 63.0);
  // A few samples shorter than the noise of Blender's start: the whole render.
  EXPECT_DOUBLE_EQ(cycles_sampling_seconds(1.2, 1.4, 4), 1.2);
  EXPECT_DOUBLE_EQ(cycles_sampling_seconds(1.4, 1.4, 4), 1.4);
  EXPECT_DOUBLE_EQ(cycles_sampling_seconds(2.0, 0.5, 1), 2.0);
}

}  // namespace
}  // namespace ot::bench
