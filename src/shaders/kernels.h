// The CPU mirrors of the GLSL kernels: each struct includes the shared .glsl files in its
// body, and its members carry the names of the GLSL buffers, so the C++ code below *is*
// the GPU code, compiled for the CPU (used by tests, picking and the CPU ray caster).
#pragma once
#include <span>

#include "accel/ray_work.h"
#include "shaders/glsl_cpp.h"
#include "shaders/layout.h"

// The includes below are code, in the order the shaders include them: clang-format keeps out.
// clang-format off
namespace ot::glsl {
using namespace ot::gpu;
using uint = std::uint32_t;

// Pure functions: random numbers, sampling, normal packing, materials.
struct Functions {
#include "rng.glsl"
#include "sampling.glsl"
#include "normals.glsl"
#include "bsdf.glsl"
};

// Intersection over the scene arrays, and camera rays.
struct SceneKernel : Functions {
  std::span<const Triangle> triangles;
  std::span<const Sphere> spheres;
  FrameParams params{};
  RayWork* work = nullptr;  // counts the traversal's steps and tests where set
  void ot_work_step() { if (work) work->step(); }
  void ot_work_test() { if (work) work->test(); }
#include "intersect.glsl"
#include "camera.glsl"
};

struct BruteKernel : SceneKernel {
#include "trace_brute.glsl"
};

struct OctreeKernel : SceneKernel {
  std::span<const OctreeNode> octree_nodes;
  std::span<const uint> prim_indices;
#include "leaf.glsl"
#include "shift_stack.glsl"
#include "trace_octree.glsl"
};

struct BvhKernel : SceneKernel {
  std::span<const BvhNode> bvh_nodes;
  std::span<const uint> prim_indices;
#include "leaf.glsl"
#include "shift_stack.glsl"
#include "trace_bvh.glsl"
};

}  // namespace ot::glsl
// clang-format on
