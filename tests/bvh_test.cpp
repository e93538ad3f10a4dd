// bvh.cpp: children's boxes lie inside their parent's, every valid primitive is in
// exactly one leaf whose box contains it, and the statistics count what is there.
#include <gtest/gtest.h>

#include "accel/accel.h"
#include "support/test_scenes.h"

namespace ot {
namespace {

bool inside(const Aabb& inner, vec3 bmin, vec3 bmax) {
  return inner.min.x >= bmin.x && inner.min.y >= bmin.y && inner.min.z >= bmin.z && inner.max.x <= bmax.x &&
         inner.max.y <= bmax.y && inner.max.z <= bmax.z;
}

void check_bvh(const GpuScene& gpu, const BvhParams& params) {
  Accel a = build_bvh(gpu, params);
  std::vector<int> seen(gpu.prim_count(), 0);
  std::vector<std::pair<std::uint32_t, std::uint32_t>> stack{{0u, 0u}};
  std::uint32_t height = 0;
  std::uint64_t leaves = 0;
  while (!stack.empty()) {
    auto [i, depth] = stack.back();
    stack.pop_back();
    const gpu::BvhNode& n = a.bvh_nodes[i];
    if (n.count == OT_BVH_INTERIOR) {
      for (std::uint32_t c : {n.first, n.first + 1}) {
        const gpu::BvhNode& child = a.bvh_nodes[c];
        EXPECT_TRUE(inside(Aabb{child.bmin, child.bmax}, n.bmin, n.bmax));
        stack.push_back({c, depth + 1});
      }
      continue;
    }
    ++leaves;
    height = std::max(height, depth);
    for (std::uint32_t k = 0; k < n.count; ++k) {
      std::uint32_t prim = a.prim_indices[n.first + k];
      if (k > 0) {
        EXPECT_LT(a.prim_indices[n.first + k - 1], prim) << "a leaf's list must ascend (triangles first)";
      }
      ++seen[prim];
      EXPECT_TRUE(inside(gpu.prim_bounds(prim), n.bmin, n.bmax));
    }
  }
  for (std::uint32_t p = 0; p < gpu.prim_count(); ++p) EXPECT_EQ(seen[p], gpu.valid_prim(p) ? 1 : 0) << p;
  EXPECT_EQ(a.stats.leaves, leaves);
  EXPECT_EQ(a.stats.height, height);
  EXPECT_EQ(a.stats.nodes, a.bvh_nodes.size());
  EXPECT_EQ(a.stats.bytes, a.bvh_nodes.size() * sizeof(gpu::BvhNode) + a.prim_indices.size() * 4);
  EXPECT_EQ(a.stats.skipped_degenerate, gpu.degenerate);
}

TEST(Bvh, Invariants) {
  test::asset("deer/deer_1508.obj");
  for (const char* scene : {"cornell-bunny.json", "cornell-deer.json"}) {
    GpuScene gpu = build_gpu_scene(load_scene(std::string(OCTRACE_SCENE_DIR) + "/" + scene));
    check_bvh(gpu, {});
    check_bvh(gpu, {1, 4, 1});
    check_bvh(gpu, {16, 32, 2});
  }
  GpuScene soup = build_gpu_scene(test::degenerate_soup_scene(500, 2));
  check_bvh(soup, {});
}

TEST(Bvh, EmptyScene) {
  GpuScene empty;
  Accel a = build_bvh(empty, {});
  ASSERT_EQ(a.bvh_nodes.size(), 1u);
  EXPECT_EQ(a.bvh_nodes[0].count, 0u);
}

// A scene of one mesh: the triangle (0,0,0), (0,1,0), (0,0,1) moved by each offset.
GpuScene shifted_triangles(const std::vector<vec3>& offsets) {
  auto mesh = std::make_shared<Mesh>();
  for (vec3 off : offsets) {
    auto b = static_cast<std::uint32_t>(mesh->positions.size());
    mesh->positions.insert(mesh->positions.end(), {off, off + vec3(0, 1, 0), off + vec3(0, 0, 1)});
    mesh->faces.emplace_back(b, b + 1, b + 2);
  }
  return build_gpu_scene(test::single_mesh_scene(mesh, "shifted"));
}

TEST(Bvh, CoincidentCentroidsStillSplit) {
  // 100 copies of one triangle: no SAH split exists, the build halves by order.
  Accel a = build_bvh(shifted_triangles(std::vector<vec3>(100, vec3(0.0f))), {4, 16, 0});
  EXPECT_LE(a.stats.max_leaf, 4u);
  EXPECT_EQ(a.stats.references, 100u);
}

TEST(Bvh, TinyAndHugeCentroidExtents) {
  // Centroids 1e-39 apart (bins / extent would overflow to inf) and 3e38 apart (the extent
  // itself overflows): every primitive still lands in exactly one leaf.
  std::vector<vec3> tiny, huge;
  for (int i = 0; i < 40; ++i) {
    tiny.push_back(vec3(i % 2 == 0 ? 0.0f : 1e-39f, 0.0f, 0.0f));
    huge.push_back(vec3(i % 2 == 0 ? -1.5e38f : 1.5e38f, static_cast<float>(i), 0.0f));
  }
  check_bvh(shifted_triangles(tiny), {});
  check_bvh(shifted_triangles(huge), {});
}

}  // namespace
}  // namespace ot
