// Exact primitive-box overlap tests for the octree build: the separating-axis test of
// Akenine-Moeller for triangles (13 axes) and Arvo's distance test for spheres. Boxes are closed.
#pragma once
#include "core/math.h"

namespace ot {

bool triangle_overlaps_box(vec3 v0, vec3 v1, vec3 v2, const Aabb& box);
bool sphere_overlaps_box(vec3 center, float radius, const Aabb& box);

}  // namespace ot
