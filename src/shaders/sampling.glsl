// Sampling routines and their densities (solid angle unless said otherwise). Local
// frames have z along the normal. Shared by GLSL and the C++ tests.

#define OT_PI 3.14159265358979323846f
#define OT_INV_PI 0.31830988618379067154f

// Concentric square-to-disk map (Shirley and Chiu), then Malley's method.
vec2 sample_concentric_disk(vec2 u) {
  vec2 o = 2.0f * u - vec2(1.0f);
  if (o.x == 0.0f && o.y == 0.0f) return vec2(0.0f);
  float r;
  float theta;
  if (abs(o.x) > abs(o.y)) {
    r = o.x;
    theta = 0.25f * OT_PI * (o.y / o.x);
  } else {
    r = o.y;
    theta = 0.5f * OT_PI - 0.25f * OT_PI * (o.x / o.y);
  }
  return r * vec2(cos(theta), sin(theta));
}

vec3 sample_cosine_hemisphere(vec2 u) {
  vec2 d = sample_concentric_disk(u);
  float z = sqrt(max(0.0f, 1.0f - d.x * d.x - d.y * d.y));
  return vec3(d.x, d.y, z);
}

float pdf_cosine_hemisphere(float cos_theta) { return max(cos_theta, 0.0f) * OT_INV_PI; }

vec3 sample_uniform_sphere(vec2 u) {
  float z = 1.0f - 2.0f * u.x;
  float r = sqrt(max(0.0f, 1.0f - z * z));
  float phi = 2.0f * OT_PI * u.y;
  return vec3(r * cos(phi), r * sin(phi), z);
}

float pdf_uniform_sphere() { return 0.25f * OT_INV_PI; }

// Uniform directions in the cone of half-angle theta_max around z, given
// one_minus_cos_max = 1 - cos(theta_max) computed without cancellation by the caller.
vec3 sample_uniform_cone(vec2 u, float one_minus_cos_max) {
  float one_minus_cos = u.x * one_minus_cos_max;
  float cos_theta = 1.0f - one_minus_cos;
  float sin_theta = sqrt(max(0.0f, one_minus_cos * (2.0f - one_minus_cos)));
  float phi = 2.0f * OT_PI * u.y;
  return vec3(sin_theta * cos(phi), sin_theta * sin(phi), cos_theta);
}

float pdf_uniform_cone(float one_minus_cos_max) { return 1.0f / (2.0f * OT_PI * one_minus_cos_max); }

// Uniform point on a triangle as barycentrics (b1, b2) of v1 and v2; density 1 / area.
vec2 sample_uniform_triangle(vec2 u) {
  float su = sqrt(u.x);
  return vec2(u.y * su, 1.0f - su);
}

// Solid angle of the spherical triangle of the unit vectors a, b, c (Van Oosterom and
// Strackee 1983): tan(area / 2) = |a . (b x c)| / (1 + a.b + b.c + c.a), accurate also
// for small triangles, where the sum of the angles less pi cancels.
float spherical_triangle_area(vec3 a, vec3 b, vec3 c) {
  return 2.0f * atan(abs(dot(a, cross(b, c))), 1.0f + dot(a, b) + dot(b, c) + dot(c, a));
}

// The unit vector along the part of v perpendicular to the unit vector n (0 if none).
vec3 perpendicular_part(vec3 v, vec3 n) {
  vec3 w = v - dot(v, n) * n;
  float l = length(w);
  return l > 0.0f ? w / l : vec3(0.0f);
}

// A direction uniform in solid angle over the spherical triangle of the unit vectors a, b,
// c, whose solid angle is `area` (Arvo 1995, "Stratified sampling of spherical
// triangles"). u.x picks the sub-triangle a, b, c' of area u.x x area, with c' on the arc
// from a to c; u.y the point on the arc from b to c', by the cosine of its angle to b.
vec3 sample_spherical_triangle(vec3 a, vec3 b, vec3 c, float area, vec2 u) {
  vec3 n_ab = perpendicular_part(b, a);  // the arcs' directions leaving a
  vec3 n_ac = perpendicular_part(c, a);
  float cos_alpha = clamp(dot(n_ab, n_ac), -1.0f, 1.0f);  // the angle at a
  float sin_alpha = sqrt(max(0.0f, 1.0f - cos_alpha * cos_alpha));
  float alpha = acos(cos_alpha);
  float s = sin(u.x * area - alpha);
  float t = cos(u.x * area - alpha);
  float p = t - cos_alpha;
  float q = s + sin_alpha * dot(a, b);
  float den = (q * s + p * t) * sin_alpha;
  float cos_ac = den != 0.0f ? clamp(((q * t - p * s) * cos_alpha - q) / den, -1.0f, 1.0f) : 1.0f;
  vec3 c2 = cos_ac * a + sqrt(max(0.0f, 1.0f - cos_ac * cos_ac)) * n_ac;
  float z = 1.0f - u.y * (1.0f - dot(c2, b));
  return z * b + sqrt(max(0.0f, 1.0f - z * z)) * perpendicular_part(c2, b);
}

// Orthonormal basis around a unit vector n (Duff et al. 2017).
vec3 frame_tangent(vec3 n) {
  float s = n.z >= 0.0f ? 1.0f : -1.0f;
  float a = -1.0f / (s + n.z);
  float b = n.x * n.y * a;
  return vec3(1.0f + s * n.x * n.x * a, s * b, -s * n.x);
}

vec3 frame_bitangent(vec3 n) {
  float s = n.z >= 0.0f ? 1.0f : -1.0f;
  float a = -1.0f / (s + n.z);
  float b = n.x * n.y * a;
  return vec3(b, s + n.y * n.y * a, -n.y);
}

vec3 local_to_world(vec3 v, vec3 n) { return v.x * frame_tangent(n) + v.y * frame_bitangent(n) + v.z * n; }

float power_heuristic(float pdf_a, float pdf_b) {
  float a2 = pdf_a * pdf_a;
  float b2 = pdf_b * pdf_b;
  return a2 + b2 > 0.0f ? a2 / (a2 + b2) : 0.0f;
}

float luminance(vec3 c) { return dot(c, vec3(0.2126f, 0.7152f, 0.0722f)); }
