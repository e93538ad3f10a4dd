// The kernel structs, included twice (no include guard): by shaders/kernels.h as the GPU
// runs them and by accel/counting_kernels.h counting each ray's work. OT_KERNEL names
// them, OT_WORK_STEP / OT_WORK_TEST count or do nothing. Include one of those instead.
// clang-format off
// Intersection over the scene arrays, and camera rays.
struct OT_KERNEL(SceneKernel) : Functions {
  std::span<const Triangle> triangles;
  std::span<const Sphere> spheres;
  FrameParams params{};
  RayWork* work = nullptr;  // where the Counting kernels count; never null there
#include "intersect.glsl"
#include "camera.glsl"
};

struct OT_KERNEL(BruteKernel) : OT_KERNEL(SceneKernel) {
#include "trace_brute.glsl"
};

struct OT_KERNEL(OctreeKernel) : OT_KERNEL(SceneKernel) {
  std::span<const OctreeNode> octree_nodes;
  std::span<const uint> prim_indices;
#include "leaf.glsl"
#include "shift_stack.glsl"
#include "trace_octree.glsl"
};

struct OT_KERNEL(BvhKernel) : OT_KERNEL(SceneKernel) {
  std::span<const BvhNode> bvh_nodes;
  std::span<const uint> prim_indices;
#include "leaf.glsl"
#include "shift_stack.glsl"
#include "trace_bvh.glsl"
};

// clang-format on
