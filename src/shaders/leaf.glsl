// Tests the primitives of one leaf, prim_indices[first .. first + count): first its
// triangles, then its spheres. The builds keep every leaf's list ascending, and sphere ids
// follow triangle ids, so the triangles come first. Two loops rather than one test that
// branches per primitive: SIMD drivers that run both sides of a branch (llvmpipe) then
// pay for sphere tests only in leaves that hold spheres. In a scene without spheres
// (OT_NO_SPHERES, see intersect.glsl) every entry is a triangle, and the loop is one.
// Returns true when any_hit is set and something was hit: the caller stops there.
// Included by accel.glsl for the octree and the BVH, whose leaves index prim_indices.

#ifndef __cplusplus
layout(std430, binding = OT_BINDING_INDICES) readonly buffer PrimIndexBuffer { uint prim_indices[]; };
#endif
#if defined(OT_TEXEL_FETCH)  // see triangle_v0 in intersect.glsl
layout(binding = OT_UNIT_INDICES) uniform usamplerBuffer index_texels;
uint prim_index(uint k) { return texelFetch(index_texels, int(k)).x; }
#else
uint prim_index(uint k) { return prim_indices[k]; }
#endif

bool leaf_hits(uint first, uint count, vec3 o, vec3 d, float tmin, bool any_hit, OT_INOUT(Hit) best) {
  uint end = first + count;
  uint k = first;
  uint num_triangles = params.num_triangles;  // read once: drivers may not hoist it
  for (; k < end; ++k) {
    uint prim = prim_index(k);
#if !defined(OT_NO_SPHERES)
    if (prim >= num_triangles) break;  // the spheres follow
#endif
    if (consider_triangle(prim, o, d, tmin, best) && any_hit) return true;
  }
#if !defined(OT_NO_SPHERES)
  for (; k < end; ++k) {
    if (consider_sphere(prim_index(k) - num_triangles, o, d, tmin, best) && any_hit) return true;
  }
#endif
  if (k < end) ot_loop_truncated = 1u;
  return false;
}
