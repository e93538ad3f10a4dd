// An outside reference for ray casting: the same rays traced on the CPU, on every core, by
// Intel's Embree 3 (Debian's libembree-dev). Compiled only where CMake found Embree
// (OCTRACE_HAVE_EMBREE).
#pragma once
#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "scene/gpu_scene.h"

namespace ot::bench {

struct EmbreeCast {
  double seconds = 0.0;  // per repetition
  std::uint64_t rays_hit = 0;
  std::vector<std::uint32_t> prims;  // octrace primitive index per ray (OT_NO_PRIM: none)
};

class EmbreeReference {
public:
  // Triangles (degenerate ones left out) and spheres of the scene; throws ot::Error if
  // Embree fails.
  EmbreeReference(const GpuScene& scene, int threads);
  ~EmbreeReference();
  EmbreeReference(const EmbreeReference&) = delete;
  EmbreeReference& operator=(const EmbreeReference&) = delete;

  // Closest hits of every ray, split over `threads` threads.
  EmbreeCast cast(const std::vector<gpu::RayQuery>& rays, int repeats) const;

  double build_seconds() const { return build_seconds_; }
  std::int64_t bytes() const { return bytes_; }  // Embree's own allocations after the build
  int threads() const { return threads_; }
  static std::string version();

private:
  void* device_ = nullptr;
  void* scene_ = nullptr;
  std::uint32_t sphere_base_ = 0;
  int threads_ = 1;
  double build_seconds_ = 0.0;
  std::int64_t bytes_ = 0;
  std::atomic<std::int64_t> allocated_{0};  // counted by Embree's memory monitor
};

}  // namespace ot::bench
