#include "accel/accel.h"

#include <chrono>

#include "core/error.h"

namespace ot {

std::string_view accel_name(AccelKind kind) { return kAccelNames.name(kind); }

AccelKind parse_accel(std::string_view name) {
  if (auto kind = kAccelNames.find(name)) return *kind;
  throw Error("--accel", "unknown accelerator \"" + std::string(name) + "\" (expected " + kAccelNames.list() + ")");
}

float accel_margin(const Aabb& b) {
  if (b.empty()) return 1e-30f;
  float scale =
      std::max(max_component(b.extent()), std::max(max_component(glm::abs(b.min)), max_component(glm::abs(b.max))));
  return std::max(1e-5f * scale, 1e-30f);
}

void set_accel_params(gpu::FrameParams& params, const Accel& accel) {
  params.accel_min = accel.bounds.empty() ? vec3(0.0f) : accel.bounds.min;
  params.accel_max = accel.bounds.empty() ? vec3(0.0f) : accel.bounds.max;
  params.accel_root_count = static_cast<std::uint32_t>(accel.root_list.size());
  for (std::size_t k = 0; k < accel.root_list.size(); ++k) params.accel_root_list[k / 4][k % 4] = accel.root_list[k];
}

Accel build_accel(AccelKind kind, const GpuScene& scene, const AccelParams& params) {
  if (kind == AccelKind::Octree) return build_octree(scene, params.octree);
  if (kind == AccelKind::Bvh) return build_bvh(scene, params.bvh);
  Accel accel;
  accel.stats.skipped_degenerate = scene.degenerate;
  return accel;
}

}  // namespace ot
