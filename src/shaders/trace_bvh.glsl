// BVH traversal: an explicit stack of nodes with their entry distances, the nearer child
// first, and nodes farther than the closest hit so far skipped. Box tests use the slab
// method with the exit distance widened by 1 + 2 gamma(3) (Ize 2013), so no grazing ray
// misses a box it touches. Provides trace_closest and trace_any.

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

#define OT_BVH_STACK 64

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
  // Zero components become tiny ones of the same sign: no 0 * inf in the slab test.
  vec3 dd = vec3(abs(d.x) < 1e-20f ? (d.x < 0.0f ? -1e-20f : 1e-20f) : d.x,
                 abs(d.y) < 1e-20f ? (d.y < 0.0f ? -1e-20f : 1e-20f) : d.y,
                 abs(d.z) < 1e-20f ? (d.z < 0.0f ? -1e-20f : 1e-20f) : d.z);
  vec3 inv_d = vec3(1.0f) / dd;
  uint stack_node[OT_BVH_STACK];
  float stack_t[OT_BVH_STACK];
  int sp = 0;
  uint node = 0u;
  float enter = bvh_enter(0u, o, inv_d, tmin, best.t);
  bool finished = false;
  while (!finished) {
    if (enter != OT_INF && enter <= best.t * OT_T_SLACK) {
      BvhNode n = bvh_node(node);
      if (n.count == OT_BVH_INTERIOR) {
        float el = bvh_enter(n.first, o, inv_d, tmin, best.t);
        float er = bvh_enter(n.first + 1u, o, inv_d, tmin, best.t);
        uint near_node = el <= er ? n.first : n.first + 1u;
        float near_t = min(el, er);
        float far_t = max(el, er);
        if (far_t != OT_INF && sp < OT_BVH_STACK) {
          stack_node[sp] = el <= er ? n.first + 1u : n.first;
          stack_t[sp] = far_t;
          ++sp;
        }
        if (near_t != OT_INF) {
          node = near_node;
          enter = near_t;
          continue;
        }
      } else {
        if (leaf_hits(n.first, n.count, o, d, tmin, any_hit, best)) {  // an any-hit search is done
          finished = true;
          break;
        }
      }
    }
    if (sp == 0) {
      finished = true;
      continue;
    }
    --sp;
    node = stack_node[sp];
    enter = stack_t[sp];
  }
  if (!finished) ot_loop_truncated = 1u;
  return best;
}

Hit trace_closest(vec3 o, vec3 d, float tmin, float tmax) { return bvh_traverse(o, d, tmin, tmax, false); }

bool trace_any(vec3 o, vec3 d, float tmin, float tmax) {
  return bvh_traverse(o, d, tmin, tmax, true).prim != OT_NO_PRIM;
}
