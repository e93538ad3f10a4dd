// A glTF material at a surface point: PbrMaterial's factors (layout.h) times its textures
// (texture.glsl; base colour and emission sRGB, metallic-roughness G roughness and B
// metallic, clear coat R, clear-coat roughness G), times the vertex colour (COLOR_0),
// tangent-space normal maps with the bitangent sign in the tangent's w (glTF:
// b = cross(n, t.xyz) t.w; the map's green is +b), and the alpha mode. The result feeds
// pbr.glsl. Shared by GLSL and the C++ tests (needs sampling.glsl, pbr.glsl and
// texture.glsl first).
// Parameters of pbr_surface: uv holds TEXCOORD_0 in xy and TEXCOORD_1 in zw (a TextureRef
// picks one); n is the interpolated shading normal (unit, outward); vec3(tangent) the
// interpolated tangent (need not be unit or orthogonal; vec3(0) gets a generated one) and
// tangent.w = +-1; lod: log2 of the footprint's width in uv units (ray cones; a very
// negative lod reads level 0), which pbr_texture turns into each texture's mip level.

struct PbrSurface {
  PbrParams params;  // with the mapped normals: params.clearcoat_normal, and `normal`
  vec3 normal;       // the base layer's shading normal after its normal map
  vec3 emission;     // radiance, linear
  float alpha;       // coverage: 1 opaque; MASK gives 0 or 1; BLEND the factor x texture
};

// A tangent-space normal-map texel (in [0, 1], linear) around n.
vec3 normal_from_map(vec3 n, vec4 tangent, vec3 texel, float scale) {
  vec3 t = vec3(tangent) - n * dot(n, vec3(tangent));
  float len = length(t);
  t = len > 1e-8f ? t / len : frame_tangent(n);
  vec3 b = cross(n, t) * (tangent.w < 0.0f ? -1.0f : 1.0f);
  vec3 m = 2.0f * texel - vec3(1.0f);
  m = vec3(m.x * scale, m.y * scale, m.z);
  vec3 mapped = m.x * t + m.y * b + m.z * n;
  float l = length(mapped);
  return l > 1e-8f ? mapped / l : n;
}

// A mapped normal n turned toward the geometric normal ng (unit, on the side of the unit
// view direction v) just enough that v's mirror image about it leaves the surface at a
// cosine of at least t = min(0.9 ng.v, 0.01) (no steeper than v itself comes in). A normal
// map can tilt n so far that a smooth lobe would reflect v into the surface, where the path
// ends: black spots. n unchanged where its reflection already clears the surface. In the
// plane of ng and n, with a the angle from ng, the reflection's cosine is
// cos(2a) ng.v + sin(2a) x.v (x the unit part of n across ng), solved for it = t.
vec3 valid_reflection_normal(vec3 ng, vec3 v, vec3 n) {
  float cos_v = dot(ng, v);
  float t = min(0.9f * cos_v, 0.01f);
  if (cos_v <= 0.0f || dot(ng, 2.0f * dot(n, v) * n - v) >= t) return n;
  vec3 x = n - dot(n, ng) * ng;
  float len = length(x);
  if (len < 1e-7f) return ng;
  x = x / len;
  float xv = dot(x, v);
  float r = sqrt(cos_v * cos_v + xv * xv);
  float a = 0.5f * (atan(xv, cos_v) + acos(clamp(t / r, -1.0f, 1.0f)));
  a = clamp(a, 0.0f, acos(clamp(dot(n, ng), -1.0f, 1.0f)));
  return cos(a) * ng + sin(a) * x;
}

vec2 pbr_texcoord(TextureRef ref, vec4 uv) { return ref.texcoord == 1u ? vec2(uv.z, uv.w) : vec2(uv.x, uv.y); }

// lod is texture-independent (log2 of the footprint's width in uv units, as ray cones
// give it); each texture's level adds 0.5 log2 of its texels and of its transform's scale.
vec4 pbr_texture(TextureRef ref, vec4 uv, float lod, vec4 fallback) {
  if (ref.texture == OT_NO_TEXTURE) return fallback;
  TextureDesc t = textures[ref.texture];
  float level = lod + 0.5f * log2(float(t.width) * float(t.height) * abs(ref.uv_scale.x * ref.uv_scale.y));
  return tex_sample(ref, pbr_texcoord(ref, uv), level, fallback);
}

float pbr_coverage(PbrMaterial m, float alpha) {
  uint mode = m.flags & OT_PBR_ALPHA_MODE_MASK;
  if (mode == OT_ALPHA_MASK) return alpha >= m.alpha_cutoff ? 1.0f : 0.0f;
  if (mode == OT_ALPHA_BLEND) return clamp(alpha, 0.0f, 1.0f);
  return 1.0f;
}

PbrSurface pbr_surface(PbrMaterial m, vec4 uv, vec4 vertex_color, vec3 n, vec4 tangent, float lod) {
  vec4 base = m.base_color * vertex_color * pbr_texture(m.base_color_texture, uv, lod, vec4(1.0f));
  vec4 mr = pbr_texture(m.metallic_roughness_texture, uv, lod, vec4(1.0f));
  PbrSurface s;
  s.normal = n;
  if (m.normal_texture.texture != OT_NO_TEXTURE) {
    s.normal = normal_from_map(n, tangent, vec3(pbr_texture(m.normal_texture, uv, lod, vec4(0.5f, 0.5f, 1.0f, 1.0f))),
                               m.normal_scale);
  }
  vec3 coat_normal = n;
  if (m.clearcoat_normal_texture.texture != OT_NO_TEXTURE) {
    coat_normal = normal_from_map(n, tangent, vec3(pbr_texture(m.clearcoat_normal_texture, uv, lod, vec4(0.5f))), 1.0f);
  }
  float coat = m.clearcoat * pbr_texture(m.clearcoat_texture, uv, lod, vec4(1.0f)).x;
  float coat_roughness = m.clearcoat_roughness * pbr_texture(m.clearcoat_roughness_texture, uv, lod, vec4(1.0f)).y;
  s.params = PbrParams(vec3(base.x, base.y, base.z), clamp(m.metallic * mr.z, 0.0f, 1.0f),
                       clamp(m.roughness * mr.y, 0.0f, 1.0f), m.ior, m.transmission, clamp(coat, 0.0f, 1.0f),
                       clamp(coat_roughness, 0.0f, 1.0f), coat_normal);
  vec4 e = pbr_texture(m.emission_texture, uv, lod, vec4(1.0f));
  s.emission = m.emission * vec3(e.x, e.y, e.z);
  s.alpha = pbr_coverage(m, base.w);
  return s;
}

// Whether a ray passes through this hit: MASK holes always, BLEND with probability
// 1 - alpha (u uniform in [0, 1)); the same test serves camera, path and shadow rays.
bool pbr_passes_through(float alpha, float u) { return u >= alpha; }
