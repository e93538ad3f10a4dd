// Fixed, seeded sets of rays for measuring traversal alone and for the equivalence tests:
// camera rays through every pixel (jittered as the path tracer's first sample is), and
// rays leaving random surface points (uniform by area) in cosine-distributed directions
// about the normal, on a random side.
#pragma once
#include <cstdint>
#include <vector>

#include "scene/gpu_scene.h"
#include "scene/scene.h"

namespace ot {

std::vector<gpu::RayQuery> make_primary_rays(const Scene& scene, const GpuScene& gpu, int width, int height,
                                             std::uint32_t seed);
std::vector<gpu::RayQuery> make_diffuse_rays(const GpuScene& gpu, std::size_t count, std::uint32_t seed);

}  // namespace ot
