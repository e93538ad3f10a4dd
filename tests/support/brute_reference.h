// The test oracle: closest hit by brute force over every primitive, with exactly the
// arithmetic of intersect.glsl (same operations in the same order, no FMA), so its t and
// primitive equal the shared code's bit for bit. Triangles are tested eight at a time
// (AVX2 where the CPU has it) on all cores, which makes a million rays against the
// 100k-triangle dragon a matter of seconds.
#pragma once
#include <vector>

#include "scene/gpu_scene.h"

namespace ot::test {

class BruteReference {
public:
  explicit BruteReference(const GpuScene& scene);
  gpu::HitRecord closest(const gpu::RayQuery& ray) const;
  std::vector<gpu::HitRecord> closest_all(const std::vector<gpu::RayQuery>& rays) const;

private:
  const GpuScene& scene_;
  // Structure of arrays, padded to a multiple of 8 with unhittable triangles.
  std::vector<float> v0x_, v0y_, v0z_, e1x_, e1y_, e1z_, e2x_, e2y_, e2z_;
};

}  // namespace ot::test
