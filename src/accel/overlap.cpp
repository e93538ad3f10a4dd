#include "accel/overlap.h"

namespace ot {
namespace {

// Do the projections of the triangle (a, b, c relative to the box centre) and of the box
// (half extents h) onto `axis` overlap?
bool overlap_on_axis(vec3 axis, vec3 a, vec3 b, vec3 c, vec3 h) {
  float pa = glm::dot(axis, a), pb = glm::dot(axis, b), pc = glm::dot(axis, c);
  float r = h.x * std::abs(axis.x) + h.y * std::abs(axis.y) + h.z * std::abs(axis.z);
  float lo = std::min(pa, std::min(pb, pc));
  float hi = std::max(pa, std::max(pb, pc));
  return !(lo > r || hi < -r);
}

}  // namespace

bool triangle_overlaps_box(vec3 v0, vec3 v1, vec3 v2, const Aabb& box) {
  const vec3 c = box.center();
  const vec3 h = 0.5f * box.extent();
  const vec3 a = v0 - c, b = v1 - c, d = v2 - c;
  // The box's face normals: the triangle's bounds against the box.
  for (int k = 0; k < 3; ++k) {
    if (std::min(a[k], std::min(b[k], d[k])) > h[k] || std::max(a[k], std::max(b[k], d[k])) < -h[k]) return false;
  }
  const vec3 e[3] = {b - a, d - b, a - d};
  // The triangle's normal.
  if (!overlap_on_axis(glm::cross(e[0], e[1]), a, b, d, h)) return false;
  // The nine cross products of box axes and triangle edges.
  for (const vec3& edge : e) {
    for (int k = 0; k < 3; ++k) {
      vec3 axis(0.0f);
      axis[k] = 1.0f;
      if (!overlap_on_axis(glm::cross(axis, edge), a, b, d, h)) return false;
    }
  }
  return true;
}

bool sphere_overlaps_box(vec3 center, float radius, const Aabb& box) {
  vec3 q = glm::clamp(center, box.min, box.max);
  vec3 d = center - q;
  return glm::dot(d, d) <= radius * radius;
}

}  // namespace ot
