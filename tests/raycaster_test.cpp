// The GPU traversals (raycast.comp with each accelerator) against brute force on the CPU,
// for a large sample of random and special rays per mesh: same primitive, same t to 1e-6.
#include <gtest/gtest.h>

#include <cstring>

#include "accel/ray_sets.h"
#include "core/error.h"
#include "gpu_fixture.h"
#include "render/raycaster.h"
#include "support/brute_reference.h"
#include "support/test_scenes.h"

namespace ot {
namespace {

// with_none: also the GPU's own brute force (slow on big meshes under llvmpipe).
void expect_gpu_matches_brute(const GpuScene& gpu, std::size_t count, std::uint32_t seed, bool with_none = true) {
  Accel octree = build_octree(gpu, {}), bvh = build_bvh(gpu, {}), none = build_accel(AccelKind::None, gpu);
  std::vector<gpu::RayQuery> rays = test::random_rays(octree.bounds, count / 2, seed);
  std::vector<gpu::RayQuery> special = test::special_rays(gpu, octree, count - rays.size(), seed + 1);
  rays.insert(rays.end(), special.begin(), special.end());
  std::vector<gpu::HitRecord> expected = test::BruteReference(gpu).closest_all(rays);
  std::vector<const Accel*> accels{&octree, &bvh};
  if (with_none) accels.push_back(&none);
  for (const Accel* a : accels) {
    RayCaster caster(test::gl().info(), gpu, *a);
    RaycastResult r = caster.cast(rays, false);
    EXPECT_EQ(r.truncated, 0u);
    std::size_t mismatches = 0;
    std::string diff = test::compare_hits(rays, expected, r.hits, 1e-6, &mismatches);
    EXPECT_EQ(diff, "") << accel_name(a->kind);
    // Any-hit on the GPU: hit exactly when brute force found something.
    RaycastResult any = caster.cast(rays, true);
    std::size_t wrong = 0;
    for (std::size_t i = 0; i < rays.size(); ++i)
      wrong += (any.hits[i].prim != OT_NO_PRIM) != (expected[i].prim != OT_NO_PRIM);
    EXPECT_EQ(wrong, 0u) << accel_name(a->kind) << " any-hit";
  }
}

TEST(Raycast, GpuBunny) {
  expect_gpu_matches_brute(build_gpu_scene(test::mesh_scene("bunny/bunny_336.obj")), 200000, 11);
}
TEST(Raycast, GpuDeer) {
  expect_gpu_matches_brute(build_gpu_scene(test::mesh_scene("deer/deer_1508.obj")), 200000, 12);
}
TEST(Raycast, GpuDragon100k) {
  expect_gpu_matches_brute(build_gpu_scene(test::mesh_scene("dragon/dragon_100k.obj")), 100000, 13, false);
}
// More primitives than llvmpipe lets one loop iterate (65535): brute force must still see them all.
TEST(Raycast, GpuBruteForceSeesPrimitivesPastLoopLimits) {
  GpuScene gpu = build_gpu_scene(test::degenerate_soup_scene(90000, 21));
  Accel none = build_accel(AccelKind::None, gpu);
  std::vector<gpu::RayQuery> rays;
  // One ray straight at each of some triangles with ids above 65535.
  for (std::uint32_t i = 65536; i < 90000 && rays.size() < 2000; i += 17) {
    if (!gpu.valid_prim(i)) continue;
    const gpu::Triangle& t = gpu.triangles[i];
    vec3 target = t.v0 + 0.3f * t.e1 + 0.3f * t.e2, n = glm::normalize(glm::cross(t.e1, t.e2));
    rays.push_back({target + 0.001f * n, 0.0f, -n, kInf});
  }
  std::vector<gpu::HitRecord> expected = test::BruteReference(gpu).closest_all(rays);
  RayCaster caster(test::gl().info(), gpu, none);
  EXPECT_EQ(test::compare_hits(rays, expected, caster.cast(rays, false).hits, 1e-6), "");
}

// Where the driver does cut loops short (llvmpipe: 65535 iterations per invocation), the
// kernel says so and the caller refuses the answer. 70,000 copies of one triangle make an
// octree leaf that no split can shrink, and so a leaf loop longer than that budget (with
// the generic kernels: specialised ones trace an octree of one leaf by brute force's
// loop, unrolled for so many primitives, which the driver does not cut).
TEST(Raycast, LoopsCutShortByTheDriverAreReported) {
  auto mesh = std::make_shared<Mesh>();
  mesh->positions = {vec3(0, 0, 0), vec3(1, 0, 0), vec3(0, 1, 0)};
  mesh->faces.assign(70000, glm::uvec3(0, 1, 2));
  GpuScene gpu = build_gpu_scene(test::single_mesh_scene(mesh, "stack"));
  Accel octree = build_octree(gpu, {16, 12, 0, 0});  // all in the tree, none in the root list
  ASSERT_EQ(octree.stats.max_leaf, 70000u);
  std::vector<gpu::RayQuery> rays(64, gpu::RayQuery{vec3(0.2f, 0.2f, 1.0f), 0.0f, vec3(0, 0, -1), kInf});
  RayCaster caster(test::gl().info(), gpu, octree, true, false);
  RaycastResult r = caster.cast(rays, false, 1, true);
  if (test::gl().info().renderer.find("llvmpipe") != std::string::npos) {
    EXPECT_EQ(r.truncated, rays.size());
    EXPECT_THROW(caster.cast(rays, false), Error);
  } else {
    EXPECT_EQ(r.truncated, 0u);
    EXPECT_EQ(r.hits[0].prim, 0u);
  }
  RaycastResult brute = RayCaster(test::gl().info(), gpu, octree).cast(rays, false);
  EXPECT_EQ(brute.truncated, 0u);
  EXPECT_EQ(brute.hits[0].prim, 0u);
}

// Texel fetches and storage-buffer reads of the same data give the same answers, bit for
// bit; a driver whose buffer textures are too small for the scene gets storage reads. So
// do the kernels that keep their sphere code in this scene without spheres.
TEST(Raycast, TexelFetchesAndStorageReadsAgree) {
  GpuScene gpu = build_gpu_scene(test::mesh_scene("deer/deer_1508.obj"));
  Accel octree = build_octree(gpu, {}), bvh = build_bvh(gpu, {}), none = build_accel(AccelKind::None, gpu);
  std::vector<gpu::RayQuery> rays = test::random_rays(octree.bounds, 10000, 31);
  std::vector<gpu::RayQuery> special = test::special_rays(gpu, octree, 10000, 32);
  rays.insert(rays.end(), special.begin(), special.end());
  std::vector<gpu::HitRecord> expected = test::BruteReference(gpu).closest_all(rays);
  gpu::GlInfo small = test::gl().info();
  small.max_texture_buffer_texels = static_cast<std::int64_t>(3 * gpu.triangles.size() - 1);
  for (const Accel* a : {&octree, &bvh, &none}) {
    RayCaster texel(test::gl().info(), gpu, *a, true), storage(test::gl().info(), gpu, *a, false),
        too_small(small, gpu, *a, true), general(test::gl().info(), gpu, *a, true, false);
    EXPECT_TRUE(texel.texel_fetch());
    EXPECT_FALSE(storage.texel_fetch());
    EXPECT_FALSE(too_small.texel_fetch());
    EXPECT_TRUE(texel.sphere_free());
    EXPECT_FALSE(general.sphere_free());
    std::vector<gpu::HitRecord> by_texel = texel.cast(rays, false).hits;
    EXPECT_EQ(test::compare_hits(rays, expected, by_texel, 1e-6), "") << accel_name(a->kind);
    for (RayCaster* other : {&storage, &too_small, &general}) {
      std::vector<gpu::HitRecord> hits = other->cast(rays, false).hits;
      ASSERT_EQ(hits.size(), by_texel.size());
      std::size_t differ = 0;
      for (std::size_t i = 0; i < hits.size(); ++i)
        differ += std::memcmp(&hits[i], &by_texel[i], sizeof(gpu::HitRecord)) != 0;
      EXPECT_EQ(differ, 0u) << accel_name(a->kind);
    }
  }
}

TEST(Raycast, GpuDegenerateSoup) {
  expect_gpu_matches_brute(build_gpu_scene(test::degenerate_soup_scene(5000, 5)), 100000, 14);
}

TEST(Raycast, CameraAndDiffuseRaySetsAreDeterministic) {
  Scene s = load_scene(std::string(OCTRACE_SCENE_DIR) + "/cornell-bunny.json");
  GpuScene gpu = build_gpu_scene(s);
  auto a = make_primary_rays(s, gpu, 20, 10, 4), b = make_primary_rays(s, gpu, 20, 10, 4);
  ASSERT_EQ(a.size(), 200u);
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].dir, b[i].dir);
  auto d = make_diffuse_rays(gpu, 1000, 9);
  ASSERT_EQ(d.size(), 1000u);
  for (const gpu::RayQuery& r : d) EXPECT_NEAR(glm::length(r.dir), 1.0f, 1e-5f);
}

}  // namespace
}  // namespace ot
