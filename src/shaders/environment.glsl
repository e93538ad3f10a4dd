// The environment light: an equirectangular radiance map, looked up per texel (nearest)
// and importance-sampled by luminance x sin(theta) through a marginal CDF over rows and a
// conditional CDF per row. Shared by GLSL and the C++ tests (needs sampling.glsl); reads
// `env` (EnvironmentParams, layout.h) and `env_data[]` (floats), which GLSL declares in
// environment_buffer.glsl and the C++ mirror holds as members (material_kernels.h).
// Convention: a world direction d (y up) is, in the map's frame (before rotation),
//   u = 0.5 + atan2(d.x, -d.z) / (2 pi),  v = acos(d.y) / pi,
// with (u, v) = (0, 0) at the image's top-left: the image's centre is seen looking along
// -z, its right half towards +x, its top row is +y. rotate_deg turns the map about +y,
// counter-clockwise seen from above (90 degrees brings the centre to -x).
// env_eval is radiance x intensity; env_pdf is per solid angle and positive wherever
// env_eval is (the density on the unit square is a texel's luminance x sin(theta at its row)
// over their mean, divided by 2 pi^2 sin(theta) for solid angle); env_sample returns the
// radiance and pdf of the texel it sampled, which are env_eval's and env_pdf's for its
// direction but where rounding puts the direction across a texel edge (about one in 10^4).

struct EnvSample {
  vec3 dir;
  vec3 radiance;  // env_eval(dir)
  float pdf;      // env_pdf(dir), solid angle; 0 for a black map
};

// Rotations between the world and the map's frame (about +y).
vec3 env_world_to_map(vec3 d) {
  float c = env.cos_rotation;
  float s = env.sin_rotation;
  return vec3(c * d.x - s * d.z, d.y, s * d.x + c * d.z);
}

vec3 env_map_to_world(vec3 d) {
  float c = env.cos_rotation;
  float s = env.sin_rotation;
  return vec3(c * d.x + s * d.z, d.y, -s * d.x + c * d.z);
}

vec2 env_direction_to_uv(vec3 d) {
  float u = 0.5f + atan(d.x, -d.z) * (0.5f * OT_INV_PI);
  float v = acos(clamp(d.y, -1.0f, 1.0f)) * OT_INV_PI;
  return vec2(u - floor(u), v);
}

vec3 env_uv_to_direction(vec2 uv) {
  float phi = 2.0f * OT_PI * (uv.x - 0.5f);
  float theta = OT_PI * uv.y;
  float s = sin(theta);
  return vec3(s * sin(phi), cos(theta), -s * cos(phi));
}

uvec2 env_texel_of(vec2 uv) {
  return uvec2(min(uint(uv.x * float(env.width)), env.width - 1u), min(uint(uv.y * float(env.height)), env.height - 1u));
}

vec3 env_texel(uvec2 t) {
  uint i = 3u * (t.y * env.width + t.x);
  return vec3(env_data[i], env_data[i + 1u], env_data[i + 2u]);
}

// Density on the unit square of (u, v) at texel t.
float env_texel_density(uvec2 t) {
  float sin_row = sin(OT_PI * (float(t.y) + 0.5f) / float(env.height));
  return luminance(env_texel(t)) * sin_row * env.inv_integral;
}

vec3 env_eval(vec3 dir) {
  if (env.width == 0u) return vec3(0.0f);
  return env.intensity * env_texel(env_texel_of(env_direction_to_uv(env_world_to_map(dir))));
}

float env_pdf_of(uvec2 t, vec3 map_dir) {
  float sin_theta = max(sqrt(max(0.0f, 1.0f - map_dir.y * map_dir.y)), 1e-6f);
  return env_texel_density(t) / (2.0f * OT_PI * OT_PI * sin_theta);
}

float env_pdf(vec3 dir) {
  if (env.width == 0u || env.inv_integral <= 0.0f) return 0.0f;
  vec3 m = env_world_to_map(dir);
  return env_pdf_of(env_texel_of(env_direction_to_uv(m)), m);
}

// The interval i of a CDF cdf[first .. first + count] with cdf[i] <= x < cdf[i + 1], the
// last one whose width is positive where x lies on its upper end.
uint env_find_interval(uint first, uint count, float x) {
  uint lo = 0u;
  uint hi = count;
  while (hi - lo > 1u) {
    uint mid = (lo + hi) / 2u;
    if (env_data[first + mid] <= x) lo = mid;
    else hi = mid;
  }
  while (lo > 0u && env_data[first + lo + 1u] <= env_data[first + lo]) --lo;  // skip empty intervals
  return lo;
}

// The position within interval i of the CDF where x falls, in [0, 1).
float env_interval_fraction(uint first, uint i, float x) {
  float a = env_data[first + i];
  float w = env_data[first + i + 1u] - a;
  return w > 0.0f ? clamp((x - a) / w, 0.0f, 0.99999994f) : 0.5f;
}

EnvSample env_sample(vec2 u) {
  if (env.width == 0u || env.inv_integral <= 0.0f) return EnvSample(vec3(0.0f, 1.0f, 0.0f), vec3(0.0f), 0.0f);
  uint y = env_find_interval(env.marginal_offset, env.height, u.y);
  float fy = env_interval_fraction(env.marginal_offset, y, u.y);
  uint row = env.conditional_offset + y * (env.width + 1u);
  uint x = env_find_interval(row, env.width, u.x);
  float fx = env_interval_fraction(row, x, u.x);
  vec2 uv = vec2((float(x) + fx) / float(env.width), (float(y) + fy) / float(env.height));
  // The sampled texel's radiance and density: what env_eval and env_pdf give for the
  // direction, except where rounding puts it on the neighbour's side of a texel edge.
  vec3 m = env_uv_to_direction(uv);
  uvec2 t = uvec2(x, y);
  return EnvSample(env_map_to_world(m), env.intensity * env_texel(t), env_pdf_of(t, m));
}
