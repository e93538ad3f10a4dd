// octree.cpp: the tree's invariants. Every primitive that touches a leaf's cell is in
// that leaf unless it is in the root list, every primitive in a leaf touches its (widened)
// cell, interior nodes hold no primitives, content boxes hold what lies inside their cells
// (a leaf's primitives, an interior node's children's boxes), degenerate triangles never
// enter, the root list holds the largest primitives spanning half the scene, and the
// statistics count what is there.
#include <gtest/gtest.h>

#include <algorithm>

#include "accel/accel.h"
#include "accel/overlap.h"
#include "support/test_scenes.h"

namespace ot {
namespace {

struct Cell {
  std::uint32_t node;
  Aabb box;
  std::uint32_t depth;
};

// Decoding a box rounds (cell.min + extent * fraction), so a child's box may poke out of its
// parent's by an ulp of the coordinates where both end at the same cell face: the parent's
// box widened by a few ulps of its cell's coordinates.
Aabb widened_by_ulps(const Aabb& box, const Aabb& cell) {
  float eps = 4e-7f * std::max(max_component(glm::abs(cell.min)), max_component(glm::abs(cell.max)));
  return {box.min - vec3(eps), box.max + vec3(eps)};
}

std::vector<Cell> leaves_of(const Accel& a) {
  std::vector<Cell> leaves, stack{{0u, a.bounds, 0u}};
  while (!stack.empty()) {
    Cell c = stack.back();
    stack.pop_back();
    const gpu::OctreeNode& n = a.octree_nodes[c.node];
    if (n.count < OT_OCTREE_INTERIOR) {
      leaves.push_back(c);
      continue;
    }
    vec3 mid = c.box.center();
    for (unsigned k = 0; k < 8; ++k) {
      Aabb b;
      b.min = vec3(k & 4u ? mid.x : c.box.min.x, k & 2u ? mid.y : c.box.min.y, k & 1u ? mid.z : c.box.min.z);
      b.max = vec3(k & 4u ? c.box.max.x : mid.x, k & 2u ? c.box.max.y : mid.y, k & 1u ? c.box.max.z : mid.z);
      // The occupancy mask says which children are non-empty leaves or interior nodes.
      const gpu::OctreeNode& child = a.octree_nodes[n.first + k];
      EXPECT_EQ(((n.count >> k) & 1u) != 0u, child.count != 0u);
      if (child.count != 0u) {
        EXPECT_TRUE(widened_by_ulps(octree_content_box(c.box, n), c.box).contains(octree_content_box(b, child)))
            << "node " << c.node << "'s content box must hold child " << k << "'s";
      }
      stack.push_back({n.first + k, b, c.depth + 1});
    }
  }
  return leaves;
}

// The part of a primitive inside a box: the clipped triangle, or the sphere's bounds cut to the box.
Aabb part_inside(const GpuScene& s, std::uint32_t prim, const Aabb& box) {
  if (prim >= s.triangles.size()) {
    const gpu::Sphere& sp = s.spheres[prim - s.triangles.size()];
    return {glm::max(sp.center - vec3(sp.radius), box.min), glm::min(sp.center + vec3(sp.radius), box.max)};
  }
  const gpu::Triangle& t = s.triangles[prim];
  return clipped_triangle_bounds(t.v0, t.v0 + t.e1, t.v0 + t.e2, box);
}

bool touches(const GpuScene& s, std::uint32_t prim, const Aabb& box) {
  if (prim >= s.triangles.size()) {
    const gpu::Sphere& sp = s.spheres[prim - s.triangles.size()];
    return sphere_overlaps_box(sp.center, sp.radius, box);
  }
  const gpu::Triangle& t = s.triangles[prim];
  return triangle_overlaps_box(t.v0, t.v0 + t.e1, t.v0 + t.e2, box);
}

void check_invariants(const GpuScene& gpu, const OctreeParams& params) {
  Accel a = build_octree(gpu, params);
  std::vector<Cell> leaves = leaves_of(a);
  std::vector<bool> in_root_list(gpu.prim_count(), false);
  for (std::uint32_t prim : a.root_list) in_root_list[prim] = true;
  std::uint64_t refs = 0, interior = 0;
  for (const gpu::OctreeNode& n : a.octree_nodes) {
    if (n.count < OT_OCTREE_INTERIOR) continue;
    ++interior;
    EXPECT_EQ(n.first % 8u, 1u) << "children must form an aligned group (the traversal stores first / 8)";
  }
  EXPECT_EQ(a.stats.nodes, 1 + 8 * interior);
  EXPECT_EQ(a.stats.leaves, leaves.size());
  const float margin =
      1e-5f * std::max(max_component(a.bounds.extent()),
                       std::max(max_component(glm::abs(a.bounds.min)), max_component(glm::abs(a.bounds.max))));
  std::uint32_t height = 0;
  for (const Cell& c : leaves) {
    const gpu::OctreeNode& n = a.octree_nodes[c.node];
    refs += n.count;
    height = std::max(height, c.depth);
    EXPECT_LE(c.depth, static_cast<std::uint32_t>(params.max_depth));
    std::vector<bool> in_leaf(gpu.prim_count(), false);
    Aabb wide{c.box.min - vec3(2 * margin), c.box.max + vec3(2 * margin)};
    for (std::uint32_t k = 0; k < n.count; ++k) {
      std::uint32_t prim = a.prim_indices[n.first + k];
      if (k > 0) {
        EXPECT_LT(a.prim_indices[n.first + k - 1], prim) << "a leaf's list must ascend (triangles first)";
      }
      ASSERT_LT(prim, gpu.prim_count());
      EXPECT_TRUE(gpu.valid_prim(prim));
      EXPECT_FALSE(in_root_list[prim]) << "prim " << prim << " is in the root list and a leaf";
      EXPECT_TRUE(touches(gpu, prim, wide)) << "prim " << prim << " does not touch its leaf";
      // (Decoded here from the cell's lower corner, a box face on the cell's upper face can
      // come out an ulp short; the traversal takes that face's parameter from the cell's.)
      EXPECT_TRUE(widened_by_ulps(octree_content_box(c.box, n), c.box).contains(part_inside(gpu, prim, c.box)))
          << "prim " << prim << " reaches out of its leaf's content box";
      in_leaf[prim] = true;
    }
    for (std::uint32_t prim = 0; prim < gpu.prim_count(); ++prim) {
      if (gpu.valid_prim(prim) && !in_root_list[prim] && touches(gpu, prim, c.box)) {
        EXPECT_TRUE(in_leaf[prim]) << "prim " << prim << " missing from a leaf";
      }
    }
  }
  EXPECT_EQ(a.stats.references, refs);
  EXPECT_EQ(a.stats.height, height);
  EXPECT_EQ(a.stats.root_list, a.root_list.size());
  EXPECT_EQ(a.stats.bytes, a.octree_nodes.size() * 16 + (a.prim_indices.size() + a.root_list.size()) * 4);
  EXPECT_EQ(a.stats.skipped_degenerate, gpu.degenerate);
}

TEST(Octree, InvariantsOnTheBunnyScene) {
  Scene s = load_scene(std::string(OCTRACE_SCENE_DIR) + "/cornell-bunny.json");
  GpuScene gpu = build_gpu_scene(s);
  check_invariants(gpu, {});
  check_invariants(gpu, {2, 6, 1});
  check_invariants(gpu, {16, 3, 2});
  check_invariants(gpu, {16, 12, 0, 0});  // no root list: the thesis's tree
  check_invariants(gpu, {16, 12, 0, 3});
}

// The bounds of the scene's primitives not in `excluded`.
Aabb bounds_without(const GpuScene& gpu, const std::vector<std::uint32_t>& excluded) {
  Aabb b;
  for (std::uint32_t prim = 0; prim < gpu.prim_count(); ++prim) {
    if (gpu.valid_prim(prim) && !std::binary_search(excluded.begin(), excluded.end(), prim))
      b.grow(gpu.prim_bounds(prim));
  }
  return b;
}

TEST(Octree, RootListHoldsThePrimitivesSpanningHalfTheScene) {
  // The deer's Cornell box: the five walls (triangles 0-9) span the box on two axes, the
  // light (10-11) and the deer do not. The tree is built over the light and the deer alone.
  test::asset("deer/deer_1508.obj");
  Scene s = load_scene(std::string(OCTRACE_SCENE_DIR) + "/cornell-deer.json");
  GpuScene gpu = build_gpu_scene(s);
  Accel a = build_octree(gpu, {});
  EXPECT_EQ(a.root_list, (std::vector<std::uint32_t>{0, 1, 2, 3, 4, 5, 6, 7, 8, 9}));
  EXPECT_EQ(a.stats.root_list, 10u);
  Aabb rest = bounds_without(gpu, a.root_list);
  EXPECT_TRUE(a.bounds.contains(rest));
  EXPECT_LT(max_component(a.bounds.extent() - rest.extent()), 1e-3f * max_component(rest.extent()));
  EXPECT_LT(a.bounds.extent().x, 0.9f * 556.0f) << "the root must not reach the side walls";
  // Capped at 3: the largest boxes (floor and ceiling, 556 x 559.2; ties by id).
  EXPECT_EQ(build_octree(gpu, {16, 12, 0, 3}).root_list, (std::vector<std::uint32_t>{0, 1, 2}));
  // 0: every primitive in the tree, whose root is the scene's box.
  Accel thesis = build_octree(gpu, {16, 12, 0, 0});
  EXPECT_TRUE(thesis.root_list.empty());
  EXPECT_TRUE(thesis.bounds.contains(bounds_without(gpu, {})));
  EXPECT_GT(thesis.stats.references, 0u);
}

TEST(Octree, RootListOnlyScenes) {
  // One quad: both triangles span the scene; the tree is empty and the root list all there is.
  GpuScene gpu = build_gpu_scene(test::scene_from_json(
      R"({"camera": {"position": [0.5, 0.5, 3], "look_at": [0.5, 0.5, 0]}, "materials": {"m": {}},
          "objects": [{"type": "quad", "origin": [0, 0, 0], "edge_u": [1, 0, 0], "edge_v": [0, 1, 0], "material": "m"}]})"));
  Accel a = build_octree(gpu, {});
  EXPECT_EQ(a.root_list, (std::vector<std::uint32_t>{0, 1}));
  ASSERT_EQ(a.octree_nodes.size(), 1u);
  EXPECT_EQ(a.octree_nodes[0].count, 0u);
  EXPECT_EQ(a.stats.references, 0u);
}

TEST(Octree, InvariantsWithSpheresAndDegenerateTriangles) {
  Scene soup = test::degenerate_soup_scene(400, 3);
  GpuScene gpu = build_gpu_scene(soup);
  gpu.materials.push_back({vec3(0.5f), OT_MAT_DIFFUSE, vec3(0.0f), 1.5f});
  for (int i = 0; i < 50; ++i)
    gpu.spheres.push_back({vec3(-1.0f + 0.04f * i, 0.3f, 0.0f), 0.01f + 0.005f * i, 0u, 0u, 0u, 0u});
  check_invariants(gpu, {4, 8, 0});
}

TEST(Octree, EmptyAndAllDegenerateScenes) {
  GpuScene empty;
  Accel a = build_octree(empty, {});
  ASSERT_EQ(a.octree_nodes.size(), 1u);
  EXPECT_EQ(a.octree_nodes[0].count, 0u);
  Scene soup = test::degenerate_soup_scene(6, 1);  // kinds 0-5: all degenerate
  GpuScene gpu = build_gpu_scene(soup);
  Accel b = build_octree(gpu, {});
  EXPECT_EQ(b.stats.skipped_degenerate, 6u);
  EXPECT_EQ(b.stats.references, 0u);
}

TEST(Octree, StopsAtTheLimits) {
  Scene s = load_scene(std::string(OCTRACE_SCENE_DIR) + "/cornell-bunny.json");
  GpuScene gpu = build_gpu_scene(s);
  EXPECT_EQ(build_octree(gpu, {8, 0, 0}).stats.nodes, 1u);  // depth 0: the root alone
  Accel a = build_octree(gpu, {1 << 20, 16, 0});            // leaves may hold everything
  EXPECT_EQ(a.stats.nodes, 1u);
  EXPECT_EQ(a.stats.references + a.stats.root_list, gpu.prim_count());
  EXPECT_LE(build_octree(gpu, {8, 5, 0}).stats.height, 5u);
}

TEST(Octree, CoplanarOverlappingTrianglesStopSplitting) {
  // 20 copies of one quad (and a sphere above, so that the root is no flat box): every cell
  // off the quad's diagonal holds the same 20 triangles, so
  // splitting it never helps; only the diagonal's cells go on to the depth limit. (Split
  // down to depth 12 regardless, the quad would take about 4^12 = 16.8 million leaves.)
  std::string objects = R"({"type": "sphere", "center": [0.5, 0.5, 1], "radius": 0.1, "material": "m"})";
  for (int i = 0; i < 20; ++i) {
    objects +=
        R"(, {"type": "quad", "origin": [0, 0, 0.3], "edge_u": [1, 0, 0], "edge_v": [0, 1, 0], "material": "m"})";
  }
  GpuScene gpu = build_gpu_scene(test::scene_from_json(
      R"({"camera": {"position": [0.5, 0.5, 3], "look_at": [0.5, 0.5, 0]}, "materials": {"m": {}}, "objects": [)" +
      objects + "]}"));
  Accel a = build_octree(gpu, {16, 12, 0, 0});  // the quads would be in the root list
  EXPECT_LT(a.stats.nodes, 200'000u);
  EXPECT_EQ(a.stats.height, 12u);  // along the diagonal
  check_invariants(gpu, {16, 12, 0, 0});
  check_invariants(gpu, {});
}

TEST(Octree, SameTreeWithAnyNumberOfThreads) {
  test::asset("deer/deer_1508.obj");
  Scene s = load_scene(std::string(OCTRACE_SCENE_DIR) + "/cornell-deer.json");
  GpuScene gpu = build_gpu_scene(s);
  Accel one = build_octree(gpu, {8, 16, 1}), two = build_octree(gpu, {8, 16, 2}), many = build_octree(gpu, {8, 16, 7});
  for (const Accel* other : {&two, &many}) {
    ASSERT_EQ(one.octree_nodes.size(), other->octree_nodes.size());
    EXPECT_TRUE(std::equal(one.prim_indices.begin(), one.prim_indices.end(), other->prim_indices.begin()));
    for (std::size_t i = 0; i < one.octree_nodes.size(); ++i) {
      EXPECT_EQ(one.octree_nodes[i].first, other->octree_nodes[i].first);
      EXPECT_EQ(one.octree_nodes[i].count, other->octree_nodes[i].count);
    }
  }
}

}  // namespace
}  // namespace ot
