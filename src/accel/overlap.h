// Exact primitive-box overlap tests for the octree build: the separating-axis test of
// Akenine-Moeller for triangles (13 axes) and Arvo's distance test for spheres. Boxes are closed.
// Also the bounds of a triangle clipped to a box, for the octree's leaf boxes.
#pragma once
#include "core/math.h"

namespace ot {

// A triangle prepared for many box tests: its 13 candidate separating axes (the box's 3
// face normals, the triangle's normal, the 9 edge-axis cross products) and the interval
// its vertices project to on each. Testing a box then costs a dot product per axis.
class TriangleSat {
public:
  TriangleSat(vec3 v0, vec3 v1, vec3 v2);
  // Radii of boxes with half extents `half` on each axis (shared by equal boxes).
  void radii(vec3 half, float out[13]) const;
  bool overlaps(vec3 center, const float radii[13]) const;
  bool overlaps(const Aabb& box) const;

private:
  vec3 axis_[13];
  float lo_[13], hi_[13];
};

bool triangle_overlaps_box(vec3 v0, vec3 v1, vec3 v2, const Aabb& box);
// The bounds of the part of the triangle inside the box (Sutherland-Hodgman clipping
// against its six planes); empty if none is.
Aabb clipped_triangle_bounds(vec3 v0, vec3 v1, vec3 v2, const Aabb& box);
bool sphere_overlaps_box(vec3 center, float radius, const Aabb& box);

}  // namespace ot
