// ray_work.cpp: a ray's work recorded in order (steps, then the tests of the leaf they led
// to), the lock-step models of the three traversals' loops on hand-made lanes, the lanes'
// occupancy, and the counts of the real kernels (cpu_trace.cpp's count_work): brute force
// tests every primitive, a ray that misses the root costs nothing, counting never changes
// a hit, and a shadow ray stops at its first occluder.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include "accel/cpu_trace.h"
#include "accel/ray_work.h"
#include "support/test_scenes.h"

namespace ot {
namespace {

RayWork work_of(std::initializer_list<RayWork::Phase> phases) {
  RayWork w;
  w.phases = phases;
  return w;
}

TEST(RayWork, StepsAfterTestsStartTheNextPhase) {
  RayWork w;
  w.step();
  w.step();
  w.test();
  w.test();
  w.test();
  w.step();
  w.test();
  w.step();
  ASSERT_EQ(w.phases.size(), 3u);
  EXPECT_EQ(w.phases[0].steps, 2u);
  EXPECT_EQ(w.phases[0].tests, 3u);
  EXPECT_EQ(w.phases[1].steps, 1u);
  EXPECT_EQ(w.phases[1].tests, 1u);
  EXPECT_EQ(w.phases[2].steps, 1u);
  EXPECT_EQ(w.phases[2].tests, 0u);
  EXPECT_EQ(w.steps(), 4u);
  EXPECT_EQ(w.tests(), 4u);
  RayWork brute;
  brute.test();
  brute.test();
  ASSERT_EQ(brute.phases.size(), 1u);
  EXPECT_EQ(brute.phases[0].steps, 0u);
  EXPECT_EQ(brute.phases[0].tests, 2u);
}

TEST(RayWork, OctreeLanesWaitRoundByRound) {
  // Round 0: walks of 2 and 4 steps, leaves of 3 and 1 tests; round 1: one lane walks on.
  std::vector<RayWork> lanes{work_of({{2, 3}, {1, 0}}), work_of({{4, 1}})};
  LockstepWork w = lockstep_work(AccelKind::Octree, lanes);
  EXPECT_EQ(w.steps, 5u);
  EXPECT_EQ(w.tests, 3u);
}

TEST(RayWork, BvhLanesWaitVisitByVisit) {
  // Lane 0 tests 2 primitives at its 3rd visit and 4 at its 5th; lane 1 tests 5 at its 3rd.
  std::vector<RayWork> lanes{work_of({{3, 2}, {2, 4}}), work_of({{3, 5}})};
  LockstepWork w = lockstep_work(AccelKind::Bvh, lanes);
  EXPECT_EQ(w.steps, 5u);
  EXPECT_EQ(w.tests, 5u + 4u);
  std::vector<RayWork> brute{work_of({{0, 10}}), work_of({{0, 4}})};
  w = lockstep_work(AccelKind::None, brute);
  EXPECT_EQ(w.steps, 0u);
  EXPECT_EQ(w.tests, 10u);
}

TEST(RayWork, BusyLanesAreWorkOverLaneSlots) {
  // Groups of 2: {1 step 1 test, 3 steps 1 test} runs 3 + 1 iterations on 2 lanes, the
  // short last group {1, 1} 1 + 1 on its one lane.
  std::vector<RayWork> rays{work_of({{1, 1}}), work_of({{3, 1}}), work_of({{1, 1}})};
  WorkSummary s = summarize_work(AccelKind::Octree, rays, 2);
  EXPECT_EQ(s.rays, 3u);
  EXPECT_EQ(s.lanes, 2);
  EXPECT_DOUBLE_EQ(s.steps_per_ray, 5.0 / 3.0);
  EXPECT_DOUBLE_EQ(s.tests_per_ray, 1.0);
  EXPECT_DOUBLE_EQ(s.busy_steps, 5.0 / 7.0);
  EXPECT_DOUBLE_EQ(s.busy_tests, 1.0);
  WorkSummary alone = summarize_work(AccelKind::Octree, rays, 1);
  EXPECT_DOUBLE_EQ(alone.busy_steps, 1.0);
  EXPECT_DOUBLE_EQ(alone.busy_tests, 1.0);
  EXPECT_EQ(summarize_work(AccelKind::Octree, {}, 8).rays, 0u);
}

Scene small_scene() {
  return test::scene_from_json(R"({"camera": {"position": [0, 0, 5], "look_at": [0, 0, 0]},
    "materials": {"plain": {}},
    "objects": [
      {"type": "quad", "origin": [-1, -1, 0.3], "edge_u": [2, 0, 0], "edge_v": [0, 2, 0], "material": "plain"},
      {"type": "quad", "origin": [-1, -1, -1], "edge_u": [2, 0, 0], "edge_v": [0, 0, 2], "material": "plain"},
      {"type": "sphere", "center": [0.5, 0.5, 0.5], "radius": 0.25, "material": "plain"},
      {"type": "sphere", "center": [-0.5, -0.5, 0.5], "radius": 0.25, "material": "plain"}]})");
}

TEST(RayWork, KernelsCountWhatTheyTest) {
  GpuScene gpu = build_gpu_scene(small_scene());
  const std::uint32_t prims = gpu.prim_count();  // 4 triangles and 2 spheres
  ASSERT_EQ(prims, 6u);
  AccelParams params;
  params.octree.leaf_size = 1;
  params.bvh.leaf_size = 1;
  std::vector<gpu::RayQuery> rays = test::random_rays(build_accel(AccelKind::Octree, gpu, params).bounds, 2000, 7);
  for (AccelKind kind : {AccelKind::None, AccelKind::Octree, AccelKind::Bvh}) {
    Accel accel = build_accel(kind, gpu, params);
    CpuTracer tracer(gpu, accel);
    std::vector<RayWork> work(rays.size());
    for (std::size_t i = 0; i < rays.size(); ++i) {
      gpu::HitRecord plain = tracer.closest(rays[i]);
      gpu::HitRecord counted = tracer.closest(rays[i], &work[i]);
      ASSERT_EQ(plain.prim, counted.prim) << accel_name(kind) << " ray " << i;
      ASSERT_EQ(plain.t, counted.t) << accel_name(kind) << " ray " << i;
      if (kind == AccelKind::None) {
        EXPECT_EQ(work[i].tests(), prims) << "brute force tests every primitive";
        EXPECT_EQ(work[i].steps(), 0u);
      }
    }
    WorkSummary s = count_work(tracer, rays, 8, rays.size());
    EXPECT_EQ(s.rays, rays.size());
    // A sample: whole groups of 8, spread over the set (2000 rays: every 3rd of 250 groups).
    WorkSummary sample = count_work(tracer, rays, 8, 800);
    EXPECT_EQ(sample.rays, 84u * 8u);
    EXPECT_DOUBLE_EQ(s.tests_per_ray, summarize_work(kind, work, 8).tests_per_ray);
    if (kind == AccelKind::None) continue;
    EXPECT_GT(s.steps_per_ray, 0.0) << accel_name(kind);
    EXPECT_LT(s.tests_per_ray, static_cast<double>(prims)) << accel_name(kind) << " tests less than brute force";
    EXPECT_GT(s.busy_steps, 0.0);
    EXPECT_LE(s.busy_steps, 1.0);
    EXPECT_GT(s.busy_tests, 0.0);
    EXPECT_LE(s.busy_tests, 1.0);
  }
}

TEST(RayWork, ARayMissingTheOctreeCostsNothing) {
  // Nothing in the tree, that is: the root list (the two quads span the scene) is tested
  // by every ray.
  GpuScene gpu = build_gpu_scene(small_scene());
  gpu::RayQuery away{vec3(0.0f, 0.0f, 10.0f), 0.0f, vec3(0.0f, 0.0f, 1.0f), kInf};
  AccelParams params;
  params.octree.root_list = 0;
  Accel thesis = build_accel(AccelKind::Octree, gpu, params);
  RayWork w;
  EXPECT_EQ(CpuTracer(gpu, thesis).closest(away, &w).prim, OT_NO_PRIM);
  EXPECT_TRUE(w.phases.empty());
  Accel octree = build_accel(AccelKind::Octree, gpu);
  ASSERT_EQ(octree.root_list.size(), 4u);
  RayWork listed;
  EXPECT_EQ(CpuTracer(gpu, octree).closest(away, &listed).prim, OT_NO_PRIM);
  EXPECT_EQ(listed.steps(), 0u);
  EXPECT_EQ(listed.tests(), 4u);
}

// Twelve full-width quads stacked along z, 24 triangles that one ray up the z axis crosses:
// a closest-hit query tests every triangle of the leaf (or list) that holds them, an
// any-hit (shadow) query stops at the first occluder, whichever accelerator answers it.
TEST(RayWork, ShadowRaysStopAtTheFirstOccluder) {
  std::string objects;
  for (int k = 0; k < 12; ++k) {
    objects += fmt::format(R"({}{{"type": "quad", "origin": [-1, -1, {}], "edge_u": [2, 0, 0], "edge_v": [0, 2, 0],
      "material": "plain"}})",
                           k ? ", " : "", 0.1 * k);
  }
  GpuScene gpu = build_gpu_scene(test::scene_from_json(
      R"({"camera": {"position": [0, 0, 5], "look_at": [0, 0, 0]}, "materials": {"plain": {}}, "objects": [)" +
      objects + "]}"));
  ASSERT_EQ(gpu.prim_count(), 24u);
  const gpu::RayQuery up{vec3(0.1f, 0.2f, -1.0f), 0.0f, vec3(0.0f, 0.0f, 1.0f), kInf};
  const gpu::RayQuery short_of_them{up.origin, 0.0f, up.dir, 0.5f};  // ends before z = 0
  AccelParams one_leaf;  // the octree: every triangle in one leaf, none in the root list
  one_leaf.octree.leaf_size = 64;
  one_leaf.octree.root_list = 0;
  AccelParams big_leaves;  // the BVH: leaves of several quads (its SAH still splits)
  big_leaves.bvh.leaf_size = 64;
  struct Case {
    const char* name;
    AccelKind kind;
    AccelParams params;
    std::uint32_t closest_tests;  // the fewest tests the closest hit can take
  };
  for (const Case& c :
       {Case{"brute force", AccelKind::None, {}, 24}, Case{"octree, one leaf", AccelKind::Octree, one_leaf, 24},
        Case{"octree, root list", AccelKind::Octree, {}, 16}, Case{"BVH, big leaves", AccelKind::Bvh, big_leaves, 3}}) {
    Accel accel = build_accel(c.kind, gpu, c.params);
    CpuTracer tracer(gpu, accel);
    RayWork closest, any;
    gpu::HitRecord hit = tracer.closest(up, &closest);
    EXPECT_NE(hit.prim, OT_NO_PRIM) << c.name;
    EXPECT_FLOAT_EQ(hit.t, 1.0f) << c.name;
    EXPECT_GE(closest.tests(), c.closest_tests) << c.name;
    EXPECT_TRUE(tracer.any(up, &any)) << c.name;
    EXPECT_GE(any.tests(), 1u) << c.name;
    EXPECT_LE(any.tests(), 2u) << c.name << ": a shadow ray stops at its first occluder (one of the first quad's two)";
    EXPECT_FALSE(tracer.any(short_of_them)) << c.name;
  }
}

// The BVH's order and culling, pinned by its work: a quad at z = 0 (a leaf of 2 triangles)
// below 8 quads at z = 1 ... 1.07 (a leaf of 16: splitting them saves nothing). A ray up
// the z axis must visit the root, the near leaf (2 tests, a hit at t = 1), then pop the
// far leaf and skip it: its entry distance is beyond the hit. A ray down the axis meets
// the 16 first and skips the 2. Visiting the farther child first, or not skipping a node
// that starts beyond the closest hit, tests all 18 triangles.
TEST(BvhWork, NearerChildFirstAndFartherNodesSkipped) {
  std::string objects = R"({"type": "quad", "origin": [-1, -1, 0], "edge_u": [2, 0, 0], "edge_v": [0, 2, 0],
    "material": "plain"})";
  for (int k = 0; k < 8; ++k) {
    objects += fmt::format(R"(, {{"type": "quad", "origin": [-1, -1, {}], "edge_u": [2, 0, 0], "edge_v": [0, 2, 0],
      "material": "plain"}})",
                           1.0 + 0.01 * k);
  }
  GpuScene gpu = build_gpu_scene(test::scene_from_json(
      R"({"camera": {"position": [0, 0, 5], "look_at": [0, 0, 0]}, "materials": {"plain": {}}, "objects": [)" +
      objects + "]}"));
  ASSERT_EQ(gpu.prim_count(), 18u);
  AccelParams params;
  params.bvh.leaf_size = 16;
  Accel bvh = build_accel(AccelKind::Bvh, gpu, params);
  ASSERT_EQ(bvh.stats.nodes, 3u) << "the premise: a root over a leaf of 2 and a leaf of 16";
  CpuTracer tracer(gpu, bvh);
  const struct {
    const char* name;
    float z, dir, hit_t;
    std::uint64_t tests;  // the nearer leaf's triangles, and no more
  } cases[] = {{"up", -1.0f, 1.0f, 1.0f, 2u}, {"down", 3.0f, -1.0f, 3.0f - 1.07f, 16u}};
  for (const auto& c : cases) {
    for (int i = 0; i < 25; ++i) {
      const vec3 origin(-0.8f + 0.4f * static_cast<float>(i % 5), -0.8f + 0.4f * static_cast<float>(i / 5), c.z);
      RayWork w;
      gpu::HitRecord hit = tracer.closest({origin, 0.0f, vec3(0.0f, 0.0f, c.dir), kInf}, &w);
      ASSERT_NE(hit.prim, OT_NO_PRIM) << c.name << " ray " << i;
      EXPECT_NEAR(hit.t, c.hit_t, 1e-5f) << c.name << " ray " << i;
      EXPECT_LE(w.tests(), c.tests) << c.name << " ray " << i << ": the farther leaf was tested";
      EXPECT_LE(w.steps(), 3u) << c.name << " ray " << i << ": root, nearer leaf, farther leaf popped and skipped";
    }
  }
}

}  // namespace
}  // namespace ot
