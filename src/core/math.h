// Small geometric types used on the CPU side: vectors come from GLM, boxes are ours.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <glm/glm.hpp>
#include <limits>

namespace ot {

using glm::mat3;
using glm::mat4;
using glm::uvec2;
using glm::vec2;
using glm::vec3;
using glm::vec4;

inline constexpr float kPi = 3.14159265358979323846f;
inline constexpr float kInf = std::numeric_limits<float>::infinity();

inline bool finite(vec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }
inline float max_component(vec3 v) { return std::max(v.x, std::max(v.y, v.z)); }
// A triangle that can never be hit: a corner not finite, or an area that is 0, NaN or inf
// in single precision. Such triangles are counted and kept out of every accelerator.
inline bool degenerate_triangle(vec3 a, vec3 b, vec3 c) {
  const float area = 0.5f * glm::length(glm::cross(b - a, c - a));
  return !(finite(a) && finite(b) && finite(c) && std::isfinite(area) && area > 0.0f);
}

// Axis-aligned box; an empty box has min > max.
struct Aabb {
  vec3 min{kInf};
  vec3 max{-kInf};

  bool empty() const { return min.x > max.x || min.y > max.y || min.z > max.z; }
  void grow(vec3 p) {
    min = glm::min(min, p);
    max = glm::max(max, p);
  }
  void grow(const Aabb& b) {
    min = glm::min(min, b.min);
    max = glm::max(max, b.max);
  }
  vec3 extent() const { return max - min; }
  vec3 center() const { return 0.5f * (min + max); }
  float surface_area() const {
    vec3 e = glm::max(extent(), vec3(0.0f));
    return 2.0f * (e.x * e.y + e.y * e.z + e.z * e.x);
  }
  bool contains(vec3 p) const {
    return p.x >= min.x && p.y >= min.y && p.z >= min.z && p.x <= max.x && p.y <= max.y && p.z <= max.z;
  }
  // Every point of b (none, if b is empty) lies in this box.
  bool contains(const Aabb& b) const { return b.empty() || (contains(b.min) && contains(b.max)); }
};

}  // namespace ot
