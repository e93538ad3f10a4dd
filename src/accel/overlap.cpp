#include "accel/overlap.h"

namespace ot {

TriangleSat::TriangleSat(vec3 v0, vec3 v1, vec3 v2) {
  const vec3 e[3] = {v1 - v0, v2 - v1, v0 - v2};
  int n = 0;
  for (int k = 0; k < 3; ++k) {
    axis_[n] = vec3(0.0f);
    axis_[n++][k] = 1.0f;
  }
  axis_[n++] = glm::cross(e[0], e[1]);
  for (const vec3& edge : e) {
    for (int k = 0; k < 3; ++k) {
      vec3 unit(0.0f);
      unit[k] = 1.0f;
      axis_[n++] = glm::cross(unit, edge);
    }
  }
  for (int i = 0; i < 13; ++i) {
    float a = glm::dot(axis_[i], v0), b = glm::dot(axis_[i], v1), c = glm::dot(axis_[i], v2);
    lo_[i] = std::min(a, std::min(b, c));
    hi_[i] = std::max(a, std::max(b, c));
  }
}

void TriangleSat::radii(vec3 half, float out[13]) const {
  for (int i = 0; i < 13; ++i) out[i] = glm::dot(half, glm::abs(axis_[i]));
}

bool TriangleSat::overlaps(vec3 center, const float radii[13]) const {
  for (int i = 0; i < 13; ++i) {
    float c = glm::dot(axis_[i], center);
    if (lo_[i] - c > radii[i] || hi_[i] - c < -radii[i]) return false;
  }
  return true;
}

bool TriangleSat::overlaps(const Aabb& box) const {
  float r[13];
  radii(0.5f * box.extent(), r);
  return overlaps(box.center(), r);
}

bool triangle_overlaps_box(vec3 v0, vec3 v1, vec3 v2, const Aabb& box) { return TriangleSat(v0, v1, v2).overlaps(box); }

bool sphere_overlaps_box(vec3 center, float radius, const Aabb& box) {
  vec3 q = glm::clamp(center, box.min, box.max);
  vec3 d = center - q;
  return glm::dot(d, d) <= radius * radius;
}

}  // namespace ot
