// Brute force: every ray against every primitive, the triangles and then the spheres.
// Provides the two entry points every accelerator provides, trace_closest and trace_any.

// llvmpipe counts loop iterations against a budget of 65535 per invocation (see
// intersect.glsl). Scenes small enough for it use the plain loop; bigger ones
// (OT_BRUTE_UNROLL, set by the host) test 32 triangles per iteration, unrolled by hand,
// so that a 100k-triangle scene costs ~3k of the budget per ray rather than 100k.
// An any-hit search ends at the first hit by leaving the loops, not by returning from
// inside them, which llvmpipe runs markedly slower (14-22 % fewer rays/s in path tracing).
#define OT_BRUTE_STEP(k) \
  if (consider_triangle(base + (k), o, d, tmin, best) && any_hit) done = true;
#define OT_BRUTE_STEP4(k) OT_BRUTE_STEP(k) OT_BRUTE_STEP(k + 1u) OT_BRUTE_STEP(k + 2u) OT_BRUTE_STEP(k + 3u)

Hit brute_traverse(vec3 o, vec3 d, float tmin, float tmax, bool any_hit) {
  Hit best = Hit(tmax, OT_NO_PRIM, vec2(0.0f));
  uint count = params.num_triangles;
  uint base = 0u;
  bool done = false;
#if defined(OT_BRUTE_UNROLL)
  uint full = count - count % 32u;
  for (; base < full && !done; base += 32u) {
    OT_BRUTE_STEP4(0u) OT_BRUTE_STEP4(4u) OT_BRUTE_STEP4(8u) OT_BRUTE_STEP4(12u)
    OT_BRUTE_STEP4(16u) OT_BRUTE_STEP4(20u) OT_BRUTE_STEP4(24u) OT_BRUTE_STEP4(28u)
  }
#endif
  for (; base < count && !done; ++base) {
    if (consider_triangle(base, o, d, tmin, best) && any_hit) done = true;
  }
  uint s = 0u;
#if !defined(OT_NO_SPHERES)
  for (; s < params.num_spheres && !done; ++s) {
    if (consider_sphere(s, o, d, tmin, best) && any_hit) done = true;
  }
#endif
  if ((base < count || s < params.num_spheres) && !done) ot_loop_truncated = 1u;
  return best;
}

Hit trace_closest(vec3 o, vec3 d, float tmin, float tmax) { return brute_traverse(o, d, tmin, tmax, false); }

bool trace_any(vec3 o, vec3 d, float tmin, float tmax) {
  return brute_traverse(o, d, tmin, tmax, true).prim != OT_NO_PRIM;
}
