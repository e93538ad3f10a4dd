// BVH traversal: an explicit stack of nodes with their entry distances, the nearer child
// first, and nodes farther than the closest hit so far skipped. The stack is a shift
// register (shift_stack.glsl) of OT_BVH_STACK words, the tree's height + 1. Box tests use
// the slab method with the exit distance widened by 1 + 2 gamma(3) (Ize 2013), so no
// grazing ray misses a box it touches. Provides trace_closest and trace_any.

#ifndef __cplusplus
layout(std430, binding = OT_BINDING_NODES) readonly buffer BvhNodeBuffer { BvhNode bvh_nodes[]; };
#endif
#if defined(OT_TEXEL_FETCH)  // see triangle_v0 in intersect.glsl
layout(binding = OT_UNIT_NODES) uniform usamplerBuffer node_texels;
BvhNode bvh_node(uint i) {
  uvec4 lo = texelFetch(node_texels, int(2u * i));
  uvec4 hi = texelFetch(node_texels, int(2u * i + 1u));
  return BvhNode(uintBitsToFloat(lo.xyz), lo.w, uintBitsToFloat(hi.xyz), hi.w);
}
#else
BvhNode bvh_node(uint i) { return bvh_nodes[i]; }
#endif

#ifndef OT_BVH_STACK
#define OT_BVH_STACK 61  // the deepest tree: bvh.cpp's depth limit 60
#endif
#define OT_BVH_CLEAR_WORD(i) \
  stack_node[i] = 0u;          \
  stack_t[i] = OT_INF;
// Push: word i takes word i - 1 (from the bottom up); pop: word i takes word i + 1. max and
// min keep a constant index inside the array where its guard is false (GLSL rejects it).
#define OT_BVH_PUSH_WORD(i)                                                    \
  if (i > 0 && i < OT_BVH_STACK) {                                             \
    stack_node[i] = push ? stack_node[max(i - 1, 0)] : stack_node[i];         \
    stack_t[i] = push ? stack_t[max(i - 1, 0)] : stack_t[i];                  \
  }
#define OT_BVH_POP_WORD(i)                                                                  \
  if (i + 1 < OT_BVH_STACK) {                                                               \
    stack_node[i] = descend ? stack_node[i] : stack_node[min(i + 1, OT_BVH_STACK_WORDS - 1)]; \
    stack_t[i] = descend ? stack_t[i] : stack_t[min(i + 1, OT_BVH_STACK_WORDS - 1)];          \
  }

// Entry distance of the ray into node i, or OT_INF if it misses it within (tmin, tmax].
float bvh_enter(uint i, vec3 o, vec3 inv_d, float tmin, float tmax) {
  BvhNode n = bvh_node(i);
  vec3 t0 = (n.bmin - o) * inv_d;
  vec3 t1 = (n.bmax - o) * inv_d;
  vec3 tn = min(t0, t1);
  vec3 tf = max(t0, t1);
  float enter = max(max(tn.x, tn.y), max(tn.z, tmin));
  float leave = min(min(tf.x, tf.y), tf.z) * 1.0000004f;
  return enter <= leave && enter <= tmax * OT_T_SLACK ? enter : OT_INF;
}

Hit bvh_traverse(vec3 o, vec3 d, float tmin, float tmax, bool any_hit) {
  Hit best = Hit(tmax, OT_NO_PRIM, vec2(0.0f));
  // Zero components become tiny ones of the same sign (direction_floor, intersect.glsl):
  // no 0 * inf in the slab test.
  float tiny = direction_floor(d);
  vec3 dd = vec3(abs(d.x) < tiny ? (d.x < 0.0f ? -tiny : tiny) : d.x,
                 abs(d.y) < tiny ? (d.y < 0.0f ? -tiny : tiny) : d.y,
                 abs(d.z) < tiny ? (d.z < 0.0f ? -tiny : tiny) : d.z);
  vec3 inv_d = vec3(1.0f) / dd;
  uint stack_node[OT_BVH_STACK_WORDS];
  float stack_t[OT_BVH_STACK_WORDS];
  OT_UP_64(OT_BVH_CLEAR_WORD)
  int sp = 0;  // words in use
  uint node = 0u;
  float enter = bvh_enter(0u, o, inv_d, tmin, best.t);
  bool finished = false;
  while (!finished) {
    OT_WORK_STEP();
    bool push = false;     // the farther child is kept for later
    bool descend = false;  // the nearer child is next; otherwise the top of the stack
    uint near_node = 0u;
    uint far_node = 0u;
    float near_t = OT_INF;
    float far_t = OT_INF;
    if (enter != OT_INF && enter <= best.t * OT_T_SLACK) {
      BvhNode n = bvh_node(node);
      if (n.count == OT_BVH_INTERIOR) {
        float el = bvh_enter(n.first, o, inv_d, tmin, best.t);
        float er = bvh_enter(n.first + 1u, o, inv_d, tmin, best.t);
        near_node = el <= er ? n.first : n.first + 1u;
        far_node = el <= er ? n.first + 1u : n.first;
        near_t = min(el, er);
        far_t = max(el, er);
        push = far_t != OT_INF;
        descend = near_t != OT_INF;
      } else if (leaf_hits(n.first, n.count, o, d, tmin, any_hit, best)) {  // an any-hit search is done
        finished = true;
        break;
      }
    }
    if (!descend && sp == 0) {
      finished = true;
      break;
    }
    // Cannot overflow: the host sizes the stack to the tree. Were it to, the ray is flagged.
    if (push && sp >= OT_BVH_STACK) ot_loop_truncated = 1u;
    node = descend ? near_node : stack_node[0];
    enter = descend ? near_t : stack_t[0];
    OT_DOWN_64(OT_BVH_PUSH_WORD)
    stack_node[0] = push ? far_node : stack_node[0];
    stack_t[0] = push ? far_t : stack_t[0];
    OT_UP_64(OT_BVH_POP_WORD)
    sp = push ? min(sp + 1, OT_BVH_STACK) : sp - (descend ? 0 : 1);
  }
  if (!finished) ot_loop_truncated = 1u;
  return best;
}

Hit trace_closest(vec3 o, vec3 d, float tmin, float tmax) { return bvh_traverse(o, d, tmin, tmax, false); }

bool trace_any(vec3 o, vec3 d, float tmin, float tmax) {
  return bvh_traverse(o, d, tmin, tmax, true).prim != OT_NO_PRIM;
}
