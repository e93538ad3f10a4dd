// Next-event estimation: pick an emissive primitive in proportion to its power (area x
// luminance of its emission), then a point on it; densities are per solid angle seen
// from the shading point and include the pick. Spheres outside of which the point lies
// are sampled by the cone they subtend, otherwise uniformly by area; triangles by the
// solid angle they subtend (Arvo) where it is large enough for that to matter and be
// exact in floats, otherwise uniformly by area (GLSL only).

struct LightSample {
  vec3 point;
  vec3 normal;    // outward (front) normal at the point
  vec3 emission;  // radiance towards the shading point (0 from a back side)
  float pdf;
  uint prim;  // the emitter
  vec2 bary;  // triangles: the point's barycentrics of v1 and v2
};

float prim_area(uint prim) {
  if (is_triangle(prim)) return 0.5f * length(cross(triangle_e1(prim), triangle_e2(prim)));
  float r = spheres[prim - params.num_triangles].radius;
  return 4.0f * OT_PI * r * r;
}

uint prim_material(uint prim) {
  return is_triangle(prim) ? triangle_at(prim).material : spheres[prim - params.num_triangles].material;
}

float light_pick_pmf(uint prim) {
  return prim_area(prim) * luminance(materials[prim_material(prim)].emission) / params.light_power;
}

// Index of the first light whose cumulative probability exceeds u.
uint light_pick(float u) {
  uint lo = 0u;
  uint hi = params.num_lights - 1u;
  while (lo < hi) {
    uint mid = (lo + hi) / 2u;
    if (lights[mid].cdf > u) hi = mid; else lo = mid + 1u;
  }
  if (lo < hi) ot_loop_truncated = 1u;
  return lo;
}

// 1 - cos of the half-angle a sphere of radius r at squared distance dist2 subtends, or
// -1 when the point is inside.
float sphere_one_minus_cos(float r, float dist2) {
  float sin2 = r * r / dist2;
  if (sin2 >= 1.0f) return -1.0f;
  return sin2 / (1.0f + sqrt(1.0f - sin2));
}

// Below this solid angle a triangle's uniform area density is nearly uniform in solid
// angle already, and Arvo's map in floats strays from uniform (by 0.5 % at 4e-3 sr; within
// what a million samples resolve from 0.02 sr up: sampling_test); near 2 pi, where the
// point is on the triangle's plane, too.
#define OT_SOLID_ANGLE_MIN 0.02f
#define OT_SOLID_ANGLE_MAX 6.2f

// A triangle seen from p: the directions to its vertices, and the solid angle it
// subtends, or 0 where it is sampled by area.
struct SeenTriangle {
  vec3 a;
  vec3 b;
  vec3 c;
  float solid_angle;
};

SeenTriangle triangle_seen_from(Triangle tri, vec3 p) {
  SeenTriangle st;
  st.a = normalize(tri.v0 - p);
  st.b = normalize(tri.v0 + tri.e1 - p);
  st.c = normalize(tri.v0 + tri.e2 - p);
  float omega = spherical_triangle_area(st.a, st.b, st.c);
  st.solid_angle = omega > OT_SOLID_ANGLE_MIN && omega < OT_SOLID_ANGLE_MAX ? omega : 0.0f;
  return st;
}

// Barycentrics (of v1, v2) of where the ray from p along w meets the triangle's plane,
// kept inside the triangle against rounding.
vec2 triangle_bary_along(Triangle tri, vec3 p, vec3 w) {
  vec3 pv = cross(w, tri.e2);
  float det = dot(tri.e1, pv);
  if (det == 0.0f) return vec2(1.0f / 3.0f);
  vec3 sv = p - tri.v0;
  float b1 = clamp(dot(sv, pv) / det, 0.0f, 1.0f);
  float b2 = clamp(dot(w, cross(sv, tri.e1)) / det, 0.0f, 1.0f - b1);
  return vec2(b1, b2);
}

float area_to_solid_angle(float pdf_area, vec3 p, vec3 point, vec3 normal) {
  vec3 w = point - p;
  float dist2 = dot(w, w);
  float cos_l = abs(dot(normal, w)) / sqrt(dist2);
  return cos_l > 0.0f ? pdf_area * dist2 / cos_l : 0.0f;
}

// A triangle light's density per solid angle at point, without the pick.
float triangle_density(SeenTriangle st, uint prim, vec3 p, vec3 point, vec3 normal) {
  return st.solid_angle > 0.0f ? 1.0f / st.solid_angle : area_to_solid_angle(1.0f / prim_area(prim), p, point, normal);
}

// Density with which sample_light would have produced `point` on prim from p.
float light_pdf(uint prim, vec3 p, vec3 point, vec3 normal) {
  float pmf = light_pick_pmf(prim);
  if (is_triangle(prim)) return pmf * triangle_density(triangle_seen_from(triangle_at(prim), p), prim, p, point, normal);
  Sphere sph = spheres[prim - params.num_triangles];
  vec3 dc = sph.center - p;
  float omc = sphere_one_minus_cos(sph.radius, dot(dc, dc));
  if (omc > 0.0f) return pmf * pdf_uniform_cone(omc);
  return pmf * area_to_solid_angle(1.0f / prim_area(prim), p, point, normal);
}

LightSample sample_light(vec3 p, float u_pick, vec2 u) {
  LightSample ls;
  uint prim = lights[light_pick(u_pick)].prim;
  ls.prim = prim;
  ls.bary = vec2(0.0f);
  ls.emission = materials[prim_material(prim)].emission;
  if (is_triangle(prim)) {
    Triangle tri = triangle_at(prim);
    SeenTriangle st = triangle_seen_from(tri, p);
    vec2 b = st.solid_angle > 0.0f
                 ? triangle_bary_along(tri, p, sample_spherical_triangle(st.a, st.b, st.c, st.solid_angle, u))
                 : sample_uniform_triangle(u);
    ls.bary = b;
    ls.point = tri.v0 + b.x * tri.e1 + b.y * tri.e2;
    ls.normal = normalize(cross(tri.e1, tri.e2));
    ls.pdf = light_pick_pmf(prim) * triangle_density(st, prim, p, ls.point, ls.normal);
  } else {
    Sphere sph = spheres[prim - params.num_triangles];
    vec3 dc = sph.center - p;
    float dist2 = dot(dc, dc);
    float omc = sphere_one_minus_cos(sph.radius, dist2);
    if (omc > 0.0f) {
      vec3 axis = dc / sqrt(dist2);
      vec3 w = local_to_world(sample_uniform_cone(u, omc), axis);
      // Where that direction meets the sphere; at the silhouette rounding may miss it, so
      // fall back to the point of closest approach.
      vec3 f = p - sph.center;
      float b = -dot(f, w);
      vec3 l = f + b * w;
      float disc = max(0.0f, sph.radius * sph.radius - dot(l, l));
      float c = dot(f, f) - sph.radius * sph.radius;
      float q = b + sqrt(disc);
      float t = c / q;
      ls.point = p + t * w;
    } else {
      ls.point = sph.center + sph.radius * sample_uniform_sphere(u);
    }
    ls.normal = normalize(ls.point - sph.center);
    ls.pdf = light_pdf(prim, p, ls.point, ls.normal);
  }
  if (dot(ls.normal, p - ls.point) <= 0.0f) ls.emission = vec3(0.0f);  // its back side
  return ls;
}
