#include "accel/overlap.h"

#include <array>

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

namespace {

// Polygon vertices as plain arrays: the clipping indexes coordinates by axis.
using Point = std::array<float, 3>;

// Keeps the part of the convex polygon in[0 .. n) on the side s * (p[axis] - plane) >= 0;
// returns its vertex count.
inline std::size_t clip_polygon(const Point* in, std::size_t n, Point* out, int axis, float plane, float s) {
  std::size_t m = 0;
  Point a = in[n - 1];
  float da = s * (a[axis] - plane);
  for (std::size_t i = 0; i < n; ++i) {
    const Point& b = in[i];
    const float db = s * (b[axis] - plane);
    if ((da >= 0.0f) != (db >= 0.0f)) {
      const float f = da / (da - db);
      Point& p = out[m++];
      for (int k = 0; k < 3; ++k) p[k] = a[k] + (b[k] - a[k]) * f;
      p[axis] = plane;
    }
    if (db >= 0.0f) out[m++] = b;
    a = b;
    da = db;
  }
  return m;
}

}  // namespace

Aabb clipped_triangle_bounds(vec3 v0, vec3 v1, vec3 v2, const Aabb& box) {
  // A convex polygon clipped by 6 planes has at most 3 + 6 vertices. Only the planes that
  // cut the triangle's bounds are clipped against (none for a triangle inside the box).
  Point poly[2][9];  // left uninitialised: only the first n of the current one are read
  poly[0][0] = {v0.x, v0.y, v0.z};
  poly[0][1] = {v1.x, v1.y, v1.z};
  poly[0][2] = {v2.x, v2.y, v2.z};
  std::size_t n = 3;
  int cur = 0;
  const vec3 lo = glm::min(v0, glm::min(v1, v2)), hi = glm::max(v0, glm::max(v1, v2));
  for (int axis = 0; axis < 3 && n > 0; ++axis) {
    if (lo[axis] < box.min[axis]) {
      n = clip_polygon(poly[cur], n, poly[cur ^ 1], axis, box.min[axis], 1.0f);
      cur ^= 1;
    }
    if (hi[axis] > box.max[axis] && n > 0) {
      n = clip_polygon(poly[cur], n, poly[cur ^ 1], axis, box.max[axis], -1.0f);
      cur ^= 1;
    }
  }
  if (n == 0) return {};
  Point bmin = poly[cur][0], bmax = poly[cur][0];
  for (std::size_t i = 1; i < n; ++i) {
    for (int k = 0; k < 3; ++k) {
      bmin[k] = std::min(bmin[k], poly[cur][i][k]);
      bmax[k] = std::max(bmax[k], poly[cur][i][k]);
    }
  }
  return {glm::clamp(vec3(bmin[0], bmin[1], bmin[2]), box.min, box.max),
          glm::clamp(vec3(bmax[0], bmax[1], bmax[2]), box.min, box.max)};
}

bool sphere_overlaps_box(vec3 center, float radius, const Aabb& box) {
  vec3 q = glm::clamp(center, box.min, box.max);
  vec3 d = center - q;
  return glm::dot(d, d) <= radius * radius;
}

}  // namespace ot
