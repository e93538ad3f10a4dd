// Ray-primitive intersection over the scene buffers (triangles, spheres, params), and
// the robust offset of ray origins. Shared by the GLSL kernels and their C++ mirrors.
// Primitive ids: 0 .. num_triangles-1 are triangles, the rest spheres.

#define OT_INF uintBitsToFloat(0x7F800000u)

// Traversals compare a node's distance with the closest hit so far. The hit's t comes from
// the intersection test, whose rounding grows for grazing rays from far away (2.4e-5 of t
// was seen 1.6e5 units out), so a node is passed over (and a search ended) only when it
// lies beyond the hit by this factor: a primitive that rounding puts nearer is still found.
#define OT_T_SLACK 1.0001f

// The least magnitude the traversals give a direction component (a zero one included), so
// that no plane or slab parameter is 0 * inf: 1e-20 of the largest component, whatever the
// direction's length, so that the walked ray drifts by 1e-20 of the distance it travels,
// far below the build's margin; and at least 1e-30, a normal float.
float direction_floor(vec3 d) { return max(1e-20f * max(abs(d.x), max(abs(d.y), abs(d.z))), 1e-30f); }

// Set when a loop of the kernels ended before its own exit condition. Mesa's llvmpipe gives
// each invocation one budget of 65535 loop iterations, shared by every loop, and silently
// leaves loops once it is spent; the kernels report that (OT_COUNTER_TRUNCATED) rather
// than return wrong hits. Other drivers never cut loops short.
uint ot_loop_truncated = 0u;

// The triangle data of the intersection test. Drivers may read a storage buffer one lane
// at a time (Mesa's llvmpipe loads each lane's value in a loop of its own, per component);
// a buffer texture gives each lane a whole 16-byte texel per fetch. The host binds the same
// buffers both ways and compiles with OT_TEXEL_FETCH when they fit the texture limits.
#if defined(OT_TEXEL_FETCH)
layout(binding = OT_UNIT_TRIANGLES) uniform usamplerBuffer triangle_texels;
uvec4 triangle_texel(uint i, uint k) { return texelFetch(triangle_texels, int(3u * i + k)); }  // v0, e1, e2
vec3 triangle_v0(uint i) { return uintBitsToFloat(triangle_texel(i, 0u).xyz); }
vec3 triangle_e1(uint i) { return uintBitsToFloat(triangle_texel(i, 1u).xyz); }
vec3 triangle_e2(uint i) { return uintBitsToFloat(triangle_texel(i, 2u).xyz); }
Triangle triangle_at(uint i) {
  uvec4 a = triangle_texel(i, 0u), b = triangle_texel(i, 1u), c = triangle_texel(i, 2u);
  return Triangle(uintBitsToFloat(a.xyz), a.w, uintBitsToFloat(b.xyz), b.w, uintBitsToFloat(c.xyz), c.w);
}
#else
vec3 triangle_v0(uint i) { return triangles[i].v0; }
vec3 triangle_e1(uint i) { return triangles[i].e1; }
vec3 triangle_e2(uint i) { return triangles[i].e2; }
Triangle triangle_at(uint i) { return triangles[i]; }
#endif

// OT_NO_SPHERES (set by the host for a scene without spheres) leaves the sphere code out of
// the kernels: drivers that run SIMD lanes in lock step (llvmpipe) execute every branch
// some lane might take, masked, so code for a primitive the scene lacks still costs there.
// Every primitive id is then a triangle's, and branches on is_triangle fold away.
#if defined(OT_NO_SPHERES)
bool is_triangle(uint prim) { return true; }
#else
bool is_triangle(uint prim) { return prim < params.num_triangles; }
#endif

struct Hit {
  float t;
  uint prim;  // OT_NO_PRIM when nothing was hit
  vec2 uv;    // barycentrics of v1 and v2 on triangles
};

// The intersection arithmetic is spelled out so that a GPU rounds it as the C++ mirror
// does: `precise` forbids fused multiply-adds (C++ builds with -ffp-contract=off), dot
// products are summed in one stated order (drivers' dot() need not), and the only
// division is 1 / x (drivers may turn a / b into a * (1 / b)).
float dot3(vec3 a, vec3 b) {
  OT_PRECISE float r = (a.x * b.x + a.y * b.y) + a.z * b.z;
  return r;
}

// Moeller-Trumbore. Returns t in (tmin, tmax], or OT_INF.
float intersect_triangle(uint i, vec3 o, vec3 d, float tmin, float tmax, OT_OUT(vec2) uv) {
  vec3 e1 = triangle_e1(i);
  vec3 e2 = triangle_e2(i);
  OT_PRECISE vec3 p = cross(d, e2);
  OT_PRECISE float det = dot3(e1, p);
  if (det == 0.0f) return OT_INF;
  OT_PRECISE float inv_det = 1.0f / det;
  OT_PRECISE vec3 s = o - triangle_v0(i);
  OT_PRECISE float u = dot3(s, p) * inv_det;
  if (u < 0.0f || u > 1.0f) return OT_INF;
  OT_PRECISE vec3 q = cross(s, e1);
  OT_PRECISE float v = dot3(d, q) * inv_det;
  OT_PRECISE float uv_sum = u + v;
  if (v < 0.0f || uv_sum > 1.0f) return OT_INF;
  OT_PRECISE float t = dot3(e2, q) * inv_det;
  if (!(t > tmin && t <= tmax)) return OT_INF;
  uv = vec2(u, v);
  return t;
}

// The thesis's geometric solution, in the form that stays accurate for large spheres and
// far hits (Haines et al., Ray Tracing Gems ch. 7): the discriminant comes from the
// distance of the centre to the ray, and the near root from c / q. Returns t in (tmin, tmax], or OT_INF.
float intersect_sphere(uint i, vec3 o, vec3 d, float tmin, float tmax) {
  OT_PRECISE vec3 f = o - spheres[i].center;
  float r = spheres[i].radius;
  OT_PRECISE float a = dot3(d, d);
  OT_PRECISE float inv_a = 1.0f / a;
  OT_PRECISE float b = -dot3(f, d);
  OT_PRECISE vec3 l = f + (b * inv_a) * d;
  OT_PRECISE float disc = a * (r * r - dot3(l, l));
  if (disc < 0.0f) return OT_INF;
  OT_PRECISE float c = dot3(f, f) - r * r;
  OT_PRECISE float q = b + (b >= 0.0f ? 1.0f : -1.0f) * sqrt(disc);
  OT_PRECISE float t_near = c * (1.0f / q);
  OT_PRECISE float t_far = q * inv_a;
  if (t_near > t_far) {
    float tmp = t_near;
    t_near = t_far;
    t_far = tmp;
  }
  if (t_near > tmin && t_near <= tmax) return t_near;
  if (t_far > tmin && t_far <= tmax) return t_far;
  return OT_INF;
}

// Keeps the closer hit; equal distances go to the lower primitive id, so every
// accelerator picks the same primitive as brute force. Returns whether prim was hit.
bool keep_hit(float t, vec2 uv, uint prim, OT_INOUT(Hit) best) {
  if (t == OT_INF) return false;
  if (t < best.t || prim < best.prim) {
    best.t = t;
    best.prim = prim;
    best.uv = uv;
  }
  return true;
}

// Triangles and spheres have a test each rather than one that branches per primitive:
// drivers that run both sides of a branch on SIMD lanes (llvmpipe) would pay for both.
bool consider_triangle(uint i, vec3 o, vec3 d, float tmin, OT_INOUT(Hit) best) {
  OT_WORK_TEST();
  vec2 uv = vec2(0.0f);
  float t = intersect_triangle(i, o, d, tmin, best.t, uv);
  return keep_hit(t, uv, i, best);
}

bool consider_sphere(uint i, vec3 o, vec3 d, float tmin, OT_INOUT(Hit) best) {
  OT_WORK_TEST();
  return keep_hit(intersect_sphere(i, o, d, tmin, best.t), vec2(0.0f), params.num_triangles + i, best);
}

// Moves a surface point off the surface along n by a few ulps of its coordinates, so
// that a ray leaving it does not hit the same surface again (Waechter and Binder,
// Ray Tracing Gems ch. 6). n points to the side the ray leaves to.
vec3 offset_ray_origin(vec3 p, vec3 n) {
  float origin = 1.0f / 32.0f;
  float float_scale = 1.0f / 65536.0f;
  float int_scale = 256.0f;
  ivec3 of_i = ivec3(int(int_scale * n.x), int(int_scale * n.y), int(int_scale * n.z));
  vec3 p_i = vec3(intBitsToFloat(floatBitsToInt(p.x) + (p.x < 0.0f ? -of_i.x : of_i.x)),
                  intBitsToFloat(floatBitsToInt(p.y) + (p.y < 0.0f ? -of_i.y : of_i.y)),
                  intBitsToFloat(floatBitsToInt(p.z) + (p.z < 0.0f ? -of_i.z : of_i.z)));
  return vec3(abs(p.x) < origin ? p.x + float_scale * n.x : p_i.x,
              abs(p.y) < origin ? p.y + float_scale * n.y : p_i.y,
              abs(p.z) < origin ? p.z + float_scale * n.z : p_i.z);
}
