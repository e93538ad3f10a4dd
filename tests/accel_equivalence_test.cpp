// The proof that the accelerators are exact: for a million rays per mesh (random ones and
// the special ones of test_scenes.h), and for rays at slivers beside the splitting planes,
// the octree's and the BVH's closest hits, run on the CPU through the very GLSL traversal
// code, equal brute force's bit for bit (same primitive, same t); any-hit queries agree
// with them; and so after an object moves.
#include <gtest/gtest.h>

#include <cstdlib>
#include <thread>

#include "accel/cpu_trace.h"
#include "support/brute_reference.h"
#include "support/test_scenes.h"

namespace ot {
namespace {

std::vector<gpu::HitRecord> trace_all(const CpuTracer& tracer, const std::vector<gpu::RayQuery>& rays) {
  std::vector<gpu::HitRecord> out(rays.size());
  unsigned n = std::max(1u, std::thread::hardware_concurrency());
  std::vector<std::thread> threads;
  for (unsigned t = 0; t < n; ++t) {
    threads.emplace_back([&, t] {
      for (std::size_t i = t; i < rays.size(); i += n) out[i] = tracer.closest(rays[i]);
    });
  }
  for (auto& th : threads) th.join();
  return out;
}

// Half random rays, half special rays; OCTRACE_EQUIVALENCE_RAYS caps the count (the
// sanitizer run in scripts/test.sh uses a tenth).
std::vector<gpu::RayQuery> ray_set(const GpuScene& gpu, const Accel& octree, std::size_t count, std::uint32_t seed) {
  if (const char* cap = std::getenv("OCTRACE_EQUIVALENCE_RAYS")) count = std::min<std::size_t>(count, std::stoul(cap));
  Aabb bounds = octree.bounds;
  std::vector<gpu::RayQuery> rays = test::random_rays(bounds, count / 2, seed);
  std::vector<gpu::RayQuery> special = test::special_rays(gpu, octree, count - rays.size(), seed + 1);
  rays.insert(rays.end(), special.begin(), special.end());
  return rays;
}

void expect_equivalent(const GpuScene& gpu, const Accel& octree, const Accel& bvh,
                       const std::vector<gpu::RayQuery>& rays) {
  test::BruteReference brute(gpu);
  std::vector<gpu::HitRecord> expected = brute.closest_all(rays);
  std::size_t hits = 0;
  for (const gpu::HitRecord& h : expected) hits += h.prim != OT_NO_PRIM;
  EXPECT_GT(hits, rays.size() / 10) << "too few rays hit to prove anything";
  for (const Accel* accel : {&octree, &bvh}) {
    CpuTracer tracer(gpu, *accel);
    std::string diff = test::compare_hits(rays, expected, trace_all(tracer, rays), 0.0);
    EXPECT_EQ(diff, "") << accel_name(accel->kind);
    // Any-hit agrees with closest-hit, for the whole ray and for the part before the hit.
    for (std::size_t i = 0; i < rays.size(); i += 97) {
      gpu::RayQuery r = rays[i];
      EXPECT_EQ(tracer.any(r), expected[i].prim != OT_NO_PRIM) << accel_name(accel->kind) << " ray " << i;
      if (expected[i].prim != OT_NO_PRIM && expected[i].t > r.tmin * 1.01f + 1e-6f) {
        r.tmax = std::nextafter(expected[i].t, 0.0f);
        gpu::HitRecord shorter = brute.closest(r);
        EXPECT_EQ(tracer.any(r), shorter.prim != OT_NO_PRIM) << accel_name(accel->kind) << " ray " << i;
      }
    }
  }
}

void expect_equivalent(const GpuScene& gpu, std::size_t count, std::uint32_t seed) {
  Accel octree = build_octree(gpu, {}), bvh = build_bvh(gpu, {});
  expect_equivalent(gpu, octree, bvh, ray_set(gpu, octree, count, seed));
}

TEST(AccelEquivalence, Bunny336) {
  expect_equivalent(build_gpu_scene(test::mesh_scene("bunny/bunny_336.obj")), 1000000, 1);
}
TEST(AccelEquivalence, Deer) { expect_equivalent(build_gpu_scene(test::mesh_scene("deer/deer_1508.obj")), 1000000, 2); }
TEST(AccelEquivalence, Dragon100k) {
  expect_equivalent(build_gpu_scene(test::mesh_scene("dragon/dragon_100k.obj")), 1000000, 3);
}
TEST(AccelEquivalence, DegenerateSoup) {
  expect_equivalent(build_gpu_scene(test::degenerate_soup_scene(20000, 4)), 1000000, 4);
}

TEST(AccelEquivalence, SliversBesideTheSplittingPlanes) {
  test::SliverCase slivers = test::sliver_case(7);
  GpuScene gpu = build_gpu_scene(slivers.scene);
  Accel octree = build_octree(gpu, {}), bvh = build_bvh(gpu, {});
  // The planes the slivers stand beside are the tree's: the root and its children split.
  ASSERT_EQ(octree.bounds.center(), vec3(0.0f));
  const gpu::OctreeNode& root = octree.octree_nodes[0];
  ASSERT_GE(root.count, OT_OCTREE_INTERIOR);
  for (std::uint32_t c = 0; c < 8; ++c) ASSERT_GE(octree.octree_nodes[root.first + c].count, OT_OCTREE_INTERIOR) << c;
  expect_equivalent(gpu, octree, bvh, slivers.rays);
}

// The octree's root list (accel.h) holds the box's walls: the empty box (its tree holds
// only the light), the deer's box, and the deer's with the list cut to three.
TEST(AccelEquivalence, RootListScenes) {
  test::asset("deer/deer_1508.obj");
  for (const char* name : {"cornell-empty.json", "cornell-deer.json"}) {
    GpuScene gpu = build_gpu_scene(load_scene(std::string(OCTRACE_SCENE_DIR) + "/" + name));
    Accel octree = build_octree(gpu, {}), bvh = build_bvh(gpu, {});
    ASSERT_EQ(octree.root_list.size(), 10u) << name;
    expect_equivalent(gpu, octree, bvh, ray_set(gpu, octree, 200000, 8));
    Accel three = build_octree(gpu, {16, 12, 0, 3});
    ASSERT_EQ(three.root_list.size(), 3u) << name;
    expect_equivalent(gpu, three, bvh, ray_set(gpu, three, 100000, 9));
  }
}

TEST(AccelEquivalence, CornellSceneWithSpheres) {
  Scene s = load_scene(std::string(OCTRACE_SCENE_DIR) + "/cornell-bunny.json");
  GpuScene gpu = build_gpu_scene(s);
  for (int i = 0; i < 40; ++i) {
    gpu.spheres.push_back(
        {vec3(50.0f + 12.0f * i, 100.0f + 9.0f * (i % 7), 300.0f - 5.0f * i), 3.0f + (i % 5) * 8.0f, 0u, 0u, 0u, 0u});
  }
  GpuScene big_ball = gpu;
  gpu.spheres.push_back({vec3(278, -1e5f, 280), 1e5f - 0.5f, 0u, 0u, 0u, 0u});  // a huge floor sphere
  expect_equivalent(gpu, 200000, 5);
  // A ball filling half the box: the octree's root list then holds the walls' triangles
  // and, after them, a sphere.
  big_ball.spheres.push_back({vec3(278, 274, 280), 150.0f, 0u, 0u, 0u, 0u});
  Accel octree = build_octree(big_ball, {}), bvh = build_bvh(big_ball, {});
  ASSERT_EQ(octree.root_list.size(), 11u);
  EXPECT_LT(octree.root_list[9], big_ball.triangles.size());
  EXPECT_EQ(octree.root_list[10], big_ball.prim_count() - 1);
  expect_equivalent(big_ball, octree, bvh, ray_set(big_ball, octree, 200000, 6));
}

// smallpt's box: six quads, two spheres, and a light sphere of radius 600 that the ceiling
// cuts to a cap 0.27 deep, far larger than the box it lights.
TEST(AccelEquivalence, SmallptScene) {
  GpuScene gpu = build_gpu_scene(load_scene(std::string(OCTRACE_SCENE_DIR) + "/smallpt.json"));
  ASSERT_EQ(gpu.spheres.size(), 3u);
  expect_equivalent(gpu, 200000, 7);
}

TEST(AccelEquivalence, AfterMovingAnObject) {
  Scene s = load_scene(std::string(OCTRACE_SCENE_DIR) + "/cornell-bunny.json");
  GpuScene gpu = build_gpu_scene(s);
  Transform t = s.objects.back().transform;
  t.translate += vec3(-60.0f, 80.0f, -40.0f);
  t.rotate_deg.y += 45.0f;
  s.set_transform(s.objects.size() - 1, t);
  update_gpu_object(gpu, s, s.objects.size() - 1);
  GpuScene fresh = build_gpu_scene(s);
  ASSERT_EQ(fresh.triangles.size(), gpu.triangles.size());
  for (std::size_t i = 0; i < gpu.triangles.size(); ++i) EXPECT_EQ(gpu.triangles[i].v0, fresh.triangles[i].v0);
  expect_equivalent(gpu, 200000, 6);
}

}  // namespace
}  // namespace ot
