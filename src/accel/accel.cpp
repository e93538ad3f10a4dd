#include "accel/accel.h"

#include <chrono>

#include "core/error.h"

namespace ot {

std::string_view accel_name(AccelKind kind) {
  switch (kind) {
    case AccelKind::None:
      return "none";
    case AccelKind::Octree:
      return "octree";
    case AccelKind::Bvh:
      return "bvh";
  }
  return "none";
}

AccelKind parse_accel(std::string_view name) {
  if (name == "none") return AccelKind::None;
  if (name == "octree") return AccelKind::Octree;
  if (name == "bvh") return AccelKind::Bvh;
  throw Error("--accel", "unknown accelerator \"" + std::string(name) + "\" (expected none, octree or bvh)");
}

float accel_margin(const Aabb& b) {
  if (b.empty()) return 1e-30f;
  float scale =
      std::max(max_component(b.extent()), std::max(max_component(glm::abs(b.min)), max_component(glm::abs(b.max))));
  return std::max(1e-5f * scale, 1e-30f);
}

Accel build_accel(AccelKind kind, const GpuScene& scene, const AccelParams& params) {
  if (kind == AccelKind::Octree) return build_octree(scene, params.octree);
  if (kind == AccelKind::Bvh) return build_bvh(scene, params.bvh);
  Accel accel;
  accel.stats.skipped_degenerate = scene.degenerate;
  return accel;
}

}  // namespace ot
