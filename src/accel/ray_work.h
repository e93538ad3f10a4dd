// RayWork: what one ray cost a traversal, counted by the CPU mirror of the GLSL kernels
// (shaders/kernels.h): node steps (an octree child visited, a BVH node visited) and
// primitive tests, in the order they happened. WorkSummary: the means over a ray set, and
// how busy the lanes of a SIMD group would be if consecutive rays ran in lock step, as
// llvmpipe runs them (8 lanes of 32 bits on AVX2) and as GPUs do (warps of 32): a group
// runs until its slowest lane is done, and at each point of the loop for as long as its
// slowest lane needs there.
#pragma once
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace ot {

enum class AccelKind;

struct RayWork {
  // Steps walked, then the tests of the leaf they led to (tests = 0 for a last walk that
  // found nothing more to test). Brute force has one phase of tests alone.
  struct Phase {
    std::uint32_t steps = 0;
    std::uint32_t tests = 0;
  };
  std::vector<Phase> phases;

  void step() {
    if (phases.empty() || phases.back().tests > 0) phases.push_back({});
    ++phases.back().steps;
  }
  void test() {
    if (phases.empty()) phases.push_back({});
    ++phases.back().tests;
  }
  std::uint64_t steps() const;
  std::uint64_t tests() const;
};

// Loop iterations a group of lanes runs in lock step, with the loop structure of each
// traversal: the octree's while-while loop (a walk until every lane is at a leaf or done,
// then the leaf tests until every lane is done with its leaf: round by round), the BVH's
// single loop (one node per iteration, a leaf's tests inside it: visit by visit), brute
// force's one loop over the primitives.
struct LockstepWork {
  std::uint64_t steps = 0;
  std::uint64_t tests = 0;
};
LockstepWork lockstep_work(AccelKind kind, std::span<const RayWork> lanes);

struct WorkSummary {
  std::uint64_t rays = 0;
  double steps_per_ray = 0.0;
  double tests_per_ray = 0.0;
  int lanes = 0;
  // The lanes' work over the lane-iterations their groups ran: 1 when no lane ever waits.
  double busy_steps = 1.0;
  double busy_tests = 1.0;
};
// What `octrace raycast --cpu` and the bench's -cpu rows count: groups of llvmpipe's 8
// lanes spread evenly over a set, at most this many rays.
inline constexpr std::size_t kWorkRays = std::size_t(1) << 16;
inline constexpr int kWorkLanes = 8;

// Groups of `lanes` consecutive rays (the last one may be short: only its rays count).
WorkSummary summarize_work(AccelKind kind, std::span<const RayWork> rays, int lanes);

}  // namespace ot
