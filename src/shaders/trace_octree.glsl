// Octree traversal by the parametric algorithm of Revelles, Urena and Lastra (WSCG 2000).
// The plane parameters t0 (entry) and t1 (exit) per axis are computed once at the root;
// a node's mid-plane parameters tm lie halfway, and a child's come from choosing t0/tm/t1
// per axis. A ray with negative direction components is mirrored through the
// root's centre, and the mask a (4: x, 2: y, 1: z) maps the mirrored child number back.
// Children are visited front to back; an explicit stack replaces the recursion. Beyond
// the paper, a node whose content box (the part of its cell its primitives occupy) the
// ray misses is passed over. Provides trace_closest and trace_any.

#ifndef __cplusplus
layout(std430, binding = OT_BINDING_NODES) readonly buffer OctreeNodeBuffer { OctreeNode octree_nodes[]; };
#endif
#if defined(OT_TEXEL_FETCH)  // see triangle_v0 in intersect.glsl
layout(binding = OT_UNIT_NODES) uniform usamplerBuffer node_texels;
OctreeNode octree_node(uint i) {
  uvec4 texel = texelFetch(node_texels, int(i));
  return OctreeNode(texel.x, texel.y, texel.z, texel.w);
}
#else
OctreeNode octree_node(uint i) { return octree_nodes[i]; }
#endif

#ifndef OT_OCTREE_STACK
#define OT_OCTREE_STACK 25  // the deepest tree: depth limit 24
#endif
#define OT_OCTREE_CLEAR_WORD(i) stack[i] = 0u;
// Push: word i takes word i - 1 (from the bottom up); pop: word i takes word i + 1. max and
// min keep a constant index inside the array where its guard is false (GLSL rejects it).
#define OT_OCTREE_PUSH_WORD(i) \
  if (i > 0 && i < OT_OCTREE_STACK) stack[i] = push ? stack[max(i - 1, 0)] : stack[i];
#define OT_OCTREE_POP_WORD(i) \
  if (i + 1 < OT_OCTREE_STACK) stack[i] = resume ? stack[min(i + 1, OT_OCTREE_STACK_WORDS - 1)] : stack[i];

// Entry child (the paper's first_node): the ray enters a node at t_enter, the larger of
// its entry plane's t0 and tmin; a mid-plane crossed before that puts the child on its
// upper side. (The paper's table compares the two other axes' tm with the entry plane's
// t0; the entry axis's own tm is never below it, so comparing all three is the same.)
// Starting at tmin rather than t0 skips the children a ray that begins inside the node
// has already left.
uint octree_first_node(vec3 tm, float t_enter) {
  return (tm.x < t_enter ? 4u : 0u) | (tm.y < t_enter ? 2u : 0u) | (tm.z < t_enter ? 1u : 0u);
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

float max3(vec3 v) { return max(v.x, max(v.y, v.z)); }
float min3(vec3 v) { return min(v.x, min(v.y, v.z)); }

// Plane parameters of the planes at fraction f of the root (per axis): t = t0 + (t1 - t0) f.
// Revelles' midpoint recursion gives the same values; computing them from the cell's
// integer coordinates (f = i / 2^level, exact) gives each plane one value wherever it is
// met, and lets a stack word hold only a child group, a depth and the next child.
// Cells stay below 2^26, so the signed conversion (one instruction on x86, where unsigned
// ones take several) gives the same floats.
vec3 octree_plane_t(vec3 root_t0, vec3 root_dt, uvec3 cell, float scale) {
  return root_t0 + root_dt * (vec3(ivec3(cell)) * scale);
}

// A content box corner's three fractions of the cell (layout.h), in 1/2^OT_OCTREE_BOX_BITS.
vec3 octree_box_steps(uint bits) {
  uvec3 k = uvec3(bits, bits >> OT_OCTREE_BOX_BITS, bits >> (2u * OT_OCTREE_BOX_BITS)) &
            uvec3((1u << OT_OCTREE_BOX_BITS) - 1u);
  return vec3(ivec3(k));
}

// Whether the ray meets a node's content box within [tmin, tmax], from the plane
// parameters ct0 / ct1 of its cell and dq, the parameter step of one box unit per axis.
// For the mirrored ray a mirrored axis takes the box flipped: its near face is the far
// one, k units from the cell's lower face becoming 1023 - k = k ^ 1023. `flip` has 1023 in
// the fields of the mirrored axes; the far faces are counted from the cell's upper face.
// The build rounds boxes outwards by more than this rounds, and a box face on a cell face
// has the cell's own parameter.
bool octree_box_met(OctreeNode node, vec3 ct0, vec3 ct1, vec3 dq, uint flip, float tmin, float tmax) {
  const uint all = (1u << (3u * OT_OCTREE_BOX_BITS)) - 1u;
  uint swap = (node.box_lo ^ node.box_hi) & flip;
  uint near_bits = node.box_lo ^ swap ^ flip;
  uint far_bits = node.box_hi ^ swap ^ flip ^ all;
  float enter = max3(ct0 + dq * octree_box_steps(near_bits));
  float leave = min3(ct1 - dq * octree_box_steps(far_bits));
  return enter <= leave * OT_T_SLACK && leave >= tmin && enter <= tmax * OT_T_SLACK;
}

// The root list (accel.h: the few primitives spanning much of the scene), tested before
// the walk; its closest hit bounds the walk. Its ids are constants of the kernel
// (OT_ROOT_LIST, set by the host) or come from the parameter block, so every lane tests
// the same primitive at the same time, as in brute force, and no lane first reads an
// index of its own (as a leaf's test does, which costs llvmpipe about half as much again).
#if defined(OT_ROOT_LIST)
const uint octree_root_ids[] = uint[](OT_ROOT_LIST);
uint octree_root_count() { return uint(octree_root_ids.length()); }
uint octree_root_id(uint k) { return octree_root_ids[k]; }
#else
uint octree_root_count() { return params.accel_root_count; }
uint octree_root_id(uint k) { return params.accel_root_list[k >> 2u][k & 3u]; }
#endif
// The list ascends, so its triangles come first: two loops, as in leaf.glsl.
bool octree_root_list_hits(vec3 o, vec3 d, float tmin, bool any_hit, OT_INOUT(Hit) best) {
  uint count = octree_root_count();
  bool done = false;
  uint k = 0u;
  for (; k < count && !done; ++k) {
    uint prim = octree_root_id(k);
#if !defined(OT_NO_SPHERES)
    if (prim >= params.num_triangles) break;  // the spheres follow
#endif
    done = consider_triangle(prim, o, d, tmin, best) && any_hit;
  }
#if !defined(OT_NO_SPHERES)
  for (; k < count && !done; ++k)
    done = consider_sphere(octree_root_id(k) - params.num_triangles, o, d, tmin, best) && any_hit;
#endif
  return done;
}

// The traversal proper. The node being walked is (group, depth, cell, c): its children
// are nodes[8 group + 1 ..] (children come in aligned groups of 8 after the root), it lies
// at depth `depth` and mirrored integer position `cell`, and c is the next child the ray
// visits in it. The stack keeps the walked nodes above it that still have children ahead
// (one 32-bit word each: group, depth and next child); a node whose last child is being
// entered is not kept, so every pop resumes a node with work left.
//
// Each step visits one child: drivers that run SIMD lanes in lock step (llvmpipe even
// executes both sides of every branch) pay for the whole loop body per step, so the body
// has one node load, one push and one pop, and no step only pops.
//
// The stack is a shift register (shift_stack.glsl) of OT_OCTREE_STACK words, the tree's
// height + 1 (8 for the deer, 13 for the 100k dragon): a node is kept at most once per level.
Hit octree_traverse(vec3 o, vec3 d, float tmin, float tmax, bool any_hit) {
  Hit best = Hit(tmax, OT_NO_PRIM, vec2(0.0f));
  if (octree_root_list_hits(o, d, tmin, any_hit, best)) return best;
  tmax = best.t;
  vec3 bmin = params.accel_min;
  vec3 bmax = params.accel_max;
  // Mirror negative components; a zero (or -0) component becomes a tiny positive one
  // (direction_floor, intersect.glsl), so no plane parameter is 0 * inf.
  uint a = 0u;
  vec3 ro = o;
  vec3 rd = d;
  if (d.x < 0.0f) {
    ro.x = bmin.x + bmax.x - o.x;
    rd.x = -d.x;
    a |= 4u;
  }
  if (d.y < 0.0f) {
    ro.y = bmin.y + bmax.y - o.y;
    rd.y = -d.y;
    a |= 2u;
  }
  if (d.z < 0.0f) {
    ro.z = bmin.z + bmax.z - o.z;
    rd.z = -d.z;
    a |= 1u;
  }
  rd = max(rd, vec3(direction_floor(rd)));
  const uint field = (1u << OT_OCTREE_BOX_BITS) - 1u;
  uint flip = ((a & 4u) != 0u ? field : 0u) | ((a & 2u) != 0u ? field << OT_OCTREE_BOX_BITS : 0u) |
              ((a & 1u) != 0u ? field << (2u * OT_OCTREE_BOX_BITS) : 0u);
  vec3 inv = vec3(1.0f) / rd;
  vec3 t0 = (bmin - ro) * inv;
  vec3 t1 = (bmax - ro) * inv;
  if (max3(t0) > min3(t1) || min3(t1) < tmin || max3(t0) > tmax * OT_T_SLACK) return best;
  vec3 dt = t1 - t0;

  OctreeNode root = octree_node(0u);
  if (root.count < OT_OCTREE_INTERIOR) {
    leaf_hits(root.first, root.count, o, d, tmin, any_hit, best);
    return best;
  }
  uint stack[OT_OCTREE_STACK_WORDS];
  OT_UP_32(OT_OCTREE_CLEAR_WORD)
  int sp = -1;  // the number of words in use, less one
  uint group = root.first >> 3u;
  uint depth = 0u;
  uvec3 cell = uvec3(0u);
  uint c = octree_first_node(octree_plane_t(t0, dt, uvec3(1u), 0.5f), max(max3(t0), tmin));
  bool walking = true;
  // "While-while" (Aila and Laine 2009): walk nodes until a leaf with primitives, then
  // test them, so that neighbouring rays of a SIMD group do the same kind of work.
  while (walking) {
    uint leaf_first = 0u;
    uint leaf_count = 0u;
    float leaf_exit = 0.0f;
    while (walking) {
      OT_WORK_STEP();
      float child_scale = uintBitsToFloat((126u - depth) << 23u);  // 2^-(depth + 1)
      vec3 dq = dt * uintBitsToFloat((126u - OT_OCTREE_BOX_BITS - depth) << 23u);
      uvec3 child_cell = 2u * cell + uvec3((c >> 2u) & 1u, (c >> 1u) & 1u, c & 1u);
      vec3 ct0 = octree_plane_t(t0, dt, child_cell, child_scale);
      vec3 ct1 = octree_plane_t(t0, dt, child_cell + uvec3(1u), child_scale);
      float enter = max3(ct0);
      float leave = min3(ct1);
      uint next = octree_next_node(c, ct1);
      OctreeNode node = octree_node(8u * group + 1u + (c ^ a));
      // A node whose content box the ray misses is passed over like an empty leaf.
      bool met = octree_box_met(node, ct0, ct1, dq, flip, tmin, best.t);
      // The step as selects rather than branches: a lock-step driver runs every branch
      // anyway, and pays for each variable a branch assigns.
      bool descend = node.count >= OT_OCTREE_INTERIOR && met;
      bool pop = !descend && next >= 8u;  // this node is done: resume the nearest kept one
      bool push = descend && next < 8u;   // descending keeps this node if it has more ahead
      // Cannot overflow: the host sizes the stack to the tree. Were it to, the ray is flagged.
      if (push && sp + 1 >= OT_OCTREE_STACK) ot_loop_truncated = 1u;
      uint word = (group << 8u) | (depth << 3u) | next;
      uint entry = stack[0];
      uint kept_depth = (entry >> 3u) & 31u;
      vec3 ctm = octree_plane_t(t0, dt, 2u * child_cell + uvec3(1u), 0.5f * child_scale);
      uint first = octree_first_node(ctm, max(enter, tmin));
      bool finished = pop && sp < 0;
      bool resume = pop && sp >= 0;
      group = descend ? node.first >> 3u : (resume ? entry >> 8u : group);
      cell = descend ? child_cell : (resume ? cell >> (depth - kept_depth) : cell);
      c = descend ? first : (resume ? entry & 7u : next);
      depth = descend ? depth + 1u : (resume ? kept_depth : depth);
      OT_DOWN_32(OT_OCTREE_PUSH_WORD)
      stack[0] = push ? word : stack[0];
      OT_UP_32(OT_OCTREE_POP_WORD)
      sp = push ? min(sp + 1, OT_OCTREE_STACK - 1) : sp - (resume ? 1 : 0);
      // Front to back: beyond the closest hit everything left is farther.
      if (enter > best.t * OT_T_SLACK) {
        walking = false;
        break;
      }
      walking = !finished;  // the node's own leaf, if any, is still tested
      if (node.count > 0u && node.count < OT_OCTREE_INTERIOR && met) {
        leaf_first = node.first;
        leaf_count = node.count;
        leaf_exit = leave;
        break;
      }
    }
    if (leaf_count == 0u) break;
    // A hit inside this leaf's interval is final; one beyond it only shortens the ray.
    if (leaf_hits(leaf_first, leaf_count, o, d, tmin, any_hit, best) || best.t * OT_T_SLACK <= leaf_exit) {
      walking = false;
      break;
    }
  }
  // Finishing clears `walking`; a loop cut short leaves it set.
  if (walking) ot_loop_truncated = 1u;
  return best;
}

Hit trace_closest(vec3 o, vec3 d, float tmin, float tmax) { return octree_traverse(o, d, tmin, tmax, false); }

bool trace_any(vec3 o, vec3 d, float tmin, float tmax) {
  return octree_traverse(o, d, tmin, tmax, true).prim != OT_NO_PRIM;
}
