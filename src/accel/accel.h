// The accelerator seam: each kind builds flat arrays on the CPU (octree or BVH nodes and
// one shared primitive-index array) that the GPU traverses with its trace_*.glsl file and
// the CPU with the mirror in shaders/kernels.h. "none" needs no arrays.
#pragma once
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "core/math.h"
#include "core/names.h"
#include "scene/gpu_scene.h"

namespace ot {

enum class AccelKind { None, Octree, Bvh };
inline constexpr NameTable<AccelKind, 3> kAccelNames{{"none", "octree", "bvh"}};

std::string_view accel_name(AccelKind kind);
// "none", "octree" or "bvh"; throws ot::Error otherwise.
AccelKind parse_accel(std::string_view name);

struct AccelStats {
  AccelKind kind = AccelKind::None;
  std::uint64_t nodes = 0;
  std::uint64_t leaves = 0;
  std::uint64_t empty_leaves = 0;
  std::uint32_t height = 0;      // depth of the deepest leaf; the root has depth 0
  std::uint64_t references = 0;  // primitive indices over all leaves
  std::uint64_t root_list = 0;   // octree: primitives tested before the walk (OctreeParams)
  std::uint64_t max_leaf = 0;
  std::uint64_t bytes = 0;  // nodes + indices
  double build_seconds = 0.0;
  std::uint32_t skipped_degenerate = 0;
};

// Defaults chosen by the sweeps in BENCHMARKS.md (octrace bench --sweep-octree): leaf 16
// and depth 12 trace within 8-22 % of the fastest setting of the grid (leaf 8-10 is faster
// on the deer) and build 1.5-2.2x faster than leaf 8-10, which keeps moving the dragon
// under the viewer's 100 ms.
//
// The root list: a primitive whose box spans at least half the scene's box on two axes
// (a Cornell box's wall) would be referenced by every leaf along it, and tested by every
// ray that passes near it. Up to root_list such primitives (the largest) are instead kept
// in one list that every ray tests before it walks the tree, and the tree is built over
// the rest, in their bounding box. root_list = 0 builds the thesis's octree, every
// primitive in the tree.
struct OctreeParams {
  int leaf_size = 16;                // split a node holding more primitives than this...
  int max_depth = 12;                // ...while it is shallower than this
  int threads = 0;                   // 0: all cores
  int root_list = OT_ROOT_LIST_MAX;  // the most primitives kept out of the tree (at most that)
};

struct BvhParams {
  int leaf_size = 4;
  int bins = 16;
  int threads = 0;
};

struct AccelParams {
  OctreeParams octree;
  BvhParams bvh;
};

struct Accel {
  AccelKind kind = AccelKind::None;
  Aabb bounds;                           // the octree's root box
  std::vector<std::uint32_t> root_list;  // octree: primitive ids, ascending (OctreeParams)
  std::vector<gpu::OctreeNode> octree_nodes;
  std::vector<gpu::BvhNode> bvh_nodes;
  std::vector<std::uint32_t> prim_indices;
  AccelStats stats;
};

inline constexpr int kOctreeMaxDepth = 24;

// How far both builders widen the boxes they test against: rounding in a ray-triangle
// test can accept a hit an ulp or so outside the triangle's exact bounds (a ray aimed at
// a vertex), and the traversal's box tests must not lose such a hit. Relative to the
// scene's size and to how far it lies from the origin.
float accel_margin(const Aabb& scene_bounds);

Accel build_octree(const GpuScene& scene, const OctreeParams& params);
// The content box of an octree node (layout.h: box_lo, box_hi) whose cell is `cell`.
Aabb octree_content_box(const Aabb& cell, const gpu::OctreeNode& node);
Accel build_bvh(const GpuScene& scene, const BvhParams& params);
Accel build_accel(AccelKind kind, const GpuScene& scene, const AccelParams& params = {});
// Writes what the traversals read of the accelerator besides its buffers into the kernel
// parameters: the octree's root box and its root list (length and ids).
void set_accel_params(gpu::FrameParams& params, const Accel& accel);

}  // namespace ot
