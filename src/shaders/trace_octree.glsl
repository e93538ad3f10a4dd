// Octree traversal by the parametric algorithm of Revelles, Urena and Lastra (WSCG 2000).
// The plane parameters t0 (entry) and t1 (exit) per axis are computed once at the root;
// a node's mid-plane parameters tm lie halfway, and a child's come from choosing t0/tm/t1
// per axis. A ray with negative direction components is mirrored through the
// root's centre, and the mask a (4: x, 2: y, 1: z) maps the mirrored child number back.
// Children are visited front to back; an explicit stack replaces the recursion.
// Provides trace_closest and trace_any.

#ifndef __cplusplus
layout(std430, binding = OT_BINDING_NODES) readonly buffer OctreeNodeBuffer { OctreeNode octree_nodes[]; };
layout(std430, binding = OT_BINDING_INDICES) readonly buffer PrimIndexBuffer { uint prim_indices[]; };
#endif

#ifndef OT_OCTREE_STACK
#define OT_OCTREE_STACK 24
#endif

// Entry child (the paper's first_node): the entry plane is the one with the largest t0;
// a mid-plane crossed before that entry puts the child on its upper side.
uint octree_first_node(vec3 t0, vec3 tm) {
  uint answer = 0u;
  if (t0.x > t0.y && t0.x > t0.z) {  // enters through a YZ plane
    if (tm.y < t0.x) answer |= 2u;
    if (tm.z < t0.x) answer |= 1u;
  } else if (t0.y > t0.z) {  // through an XZ plane
    if (tm.x < t0.y) answer |= 4u;
    if (tm.z < t0.y) answer |= 1u;
  } else {  // through an XY plane
    if (tm.x < t0.z) answer |= 4u;
    if (tm.y < t0.z) answer |= 2u;
  }
  return answer;
}

// Next child (the paper's new_node): leave child c through the plane of its smallest
// exit parameter; if c already is on the upper side of that axis, the ray leaves the parent (8).
uint octree_next_node(uint c, vec3 t1) {
  uint axis_bit;
  if (t1.x < t1.y) {
    axis_bit = t1.x < t1.z ? 4u : 1u;
  } else {
    axis_bit = t1.y < t1.z ? 2u : 1u;
  }
  return (c & axis_bit) != 0u ? 8u : (c | axis_bit);
}

// Per axis, the lower parameter for children on the lower side, the upper one otherwise.
vec3 octree_select(vec3 lower, vec3 upper, uint c) {
  return vec3((c & 4u) != 0u ? upper.x : lower.x, (c & 2u) != 0u ? upper.y : lower.y,
              (c & 1u) != 0u ? upper.z : lower.z);
}

float max3(vec3 v) { return max(v.x, max(v.y, v.z)); }
float min3(vec3 v) { return min(v.x, min(v.y, v.z)); }

// Plane parameters of the planes at fraction f of the root (per axis): t = t0 + (t1 - t0) f.
// Revelles' midpoint recursion gives the same values; computing them from the cell's
// integer coordinates (f = i / 2^level, exact) gives each plane one value wherever it is
// met, and lets the stack hold only a node index and the next child per level.
vec3 octree_plane_t(vec3 root_t0, vec3 root_dt, uvec3 cell, float scale) {
  return root_t0 + root_dt * (vec3(cell) * scale);
}

Hit octree_traverse(vec3 o, vec3 d, float tmin, float tmax, bool any_hit) {
  Hit best = Hit(tmax, OT_NO_PRIM, vec2(0.0f));
  vec3 bmin = params.accel_min;
  vec3 bmax = params.accel_max;
  // Mirror negative components; a zero (or -0) component becomes a tiny positive one, so
  // no plane parameter is 0 * inf. Moving 1e-20 per unit of t is far below the build's margin.
  uint a = 0u;
  vec3 ro = o;
  vec3 rd = d;
  if (d.x < 0.0f) { ro.x = bmin.x + bmax.x - o.x; rd.x = -d.x; a |= 4u; }
  if (d.y < 0.0f) { ro.y = bmin.y + bmax.y - o.y; rd.y = -d.y; a |= 2u; }
  if (d.z < 0.0f) { ro.z = bmin.z + bmax.z - o.z; rd.z = -d.z; a |= 1u; }
  rd = max(rd, vec3(1e-20f));
  vec3 inv = vec3(1.0f) / rd;
  vec3 t0 = (bmin - ro) * inv;
  vec3 t1 = (bmax - ro) * inv;
  if (max3(t0) > min3(t1) || min3(t1) < tmin || max3(t0) > tmax * OT_T_SLACK) return best;
  vec3 dt = t1 - t0;

  OctreeNode root = octree_nodes[0];
  if (root.count < OT_OCTREE_INTERIOR) {
    uint k = 0u;
    for (; k < root.count; ++k) {
      if (consider_prim(prim_indices[root.first + k], o, d, tmin, best) && any_hit) return best;
    }
    if (k < root.count) ot_loop_truncated = 1u;
    return best;
  }
  // stack[level] = index of the node's first child * 16 + the next child to visit (8: none left);
  // `cell` is the mirrored integer position of the node on top, at `level`.
  uint stack[OT_OCTREE_STACK];
  stack[0] = (root.first << 4u) | octree_first_node(t0, octree_plane_t(t0, dt, uvec3(1u), 0.5f));
  int level = 0;
  uvec3 cell = uvec3(0u);
  // "While-while" (Aila and Laine 2009): walk nodes until a leaf with primitives, then
  // test them, so that neighbouring rays of a SIMD group do the same kind of work.
  while (level >= 0) {
    uint leaf_first = 0u;
    uint leaf_count = 0u;
    float leaf_exit = 0.0f;
    while (level >= 0) {
      uint entry = stack[level];
      uint c = entry & 15u;
      if (c >= 8u) {
        --level;
        cell = cell >> 1u;
        continue;
      }
      float child_scale = uintBitsToFloat(uint(126 - level) << 23u);  // 2^-(level + 1)
      uvec3 child_cell = 2u * cell + uvec3((c >> 2u) & 1u, (c >> 1u) & 1u, c & 1u);
      vec3 ct0 = octree_plane_t(t0, dt, child_cell, child_scale);
      vec3 ct1 = octree_plane_t(t0, dt, child_cell + uvec3(1u), child_scale);
      stack[level] = (entry & ~15u) | octree_next_node(c, ct1);
      float enter = max3(ct0);
      float leave = min3(ct1);
      if (enter > best.t * OT_T_SLACK) return best;  // front to back: everything left is farther
      if (leave < tmin) continue;
      uint index = (entry >> 4u) + (c ^ a);
      OctreeNode node = octree_nodes[index];
      if (node.count == 0u) continue;
      if (node.count >= OT_OCTREE_INTERIOR) {
        if (level + 1 < OT_OCTREE_STACK) {
          vec3 ctm = octree_plane_t(t0, dt, 2u * child_cell + uvec3(1u), 0.5f * child_scale);
          ++level;
          stack[level] = (node.first << 4u) | octree_first_node(ct0, ctm);
          cell = child_cell;
        }
        continue;
      }
      leaf_first = node.first;
      leaf_count = node.count;
      leaf_exit = leave;
      break;
    }
    if (leaf_count == 0u) break;
    uint k = 0u;
    for (; k < leaf_count; ++k) {
      if (consider_prim(prim_indices[leaf_first + k], o, d, tmin, best) && any_hit) return best;
    }
    if (k < leaf_count) ot_loop_truncated = 1u;
    // A hit inside this leaf's interval is final; one beyond it only shortens the ray.
    if (best.t * OT_T_SLACK <= leaf_exit) return best;
  }
  // Finishing empties the stack (level < 0); a loop cut short leaves it.
  if (level >= 0) ot_loop_truncated = 1u;
  return best;
}

Hit trace_closest(vec3 o, vec3 d, float tmin, float tmax) { return octree_traverse(o, d, tmin, tmax, false); }

bool trace_any(vec3 o, vec3 d, float tmin, float tmax) {
  return octree_traverse(o, d, tmin, tmax, true).prim != OT_NO_PRIM;
}
