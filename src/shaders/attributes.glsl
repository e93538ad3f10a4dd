// GLSL only (kernels compiled with OT_PBR): the PBR materials and the triangles' vertex
// attributes (layout.h's PbrMaterial and TriangleAttributes), and what a hit on a PBR
// material needs from them: uv, vertex colour, tangent, and the uv density the ray cone
// turns into a texture level of detail (Akenine-Moeller et al. 2019, Ray Tracing Gems
// ch. 20: lod = log2(cone width / |cos|) + 0.5 log2(uv area / world area), plus each
// texture's 0.5 log2(width x height) in pbr_material.glsl).
// Spheres are mapped as the environment is (environment.glsl): u = 0.5 + atan2(n.x, -n.z) /
// (2 pi), v = acos(n.y) / pi of the outward normal, with the tangent along +u and the
// bitangent up the image.

layout(std430, binding = OT_BINDING_PBR) readonly buffer PbrBuffer { PbrMaterial pbr_materials[]; };
layout(std430, binding = OT_BINDING_ATTRIBUTES) readonly buffer AttributeBuffer { TriangleAttributes attributes[]; };

struct HitAttributes {
  vec4 uv;          // TEXCOORD_0 in xy, TEXCOORD_1 in zw
  vec4 color;       // COLOR_0, linear
  vec4 tangent;     // xyz: 0 where none is given (pbr_material.glsl then makes one); w: +-1
  float uv_density; // 0.5 log2(uv area / world area) around the hit
};

vec4 unpack_color(uvec2 c) {
  vec2 rg = unpackHalf2x16(c.x);
  vec2 ba = unpackHalf2x16(c.y);
  return vec4(rg.x, rg.y, ba.x, ba.y);
}

HitAttributes triangle_attributes(Hit hit) {
  TriangleAttributes t = attributes[hit.prim];
  vec3 b = vec3(1.0f - hit.uv.x - hit.uv.y, hit.uv.x, hit.uv.y);
  HitAttributes a;
  a.uv = b.x * t.uv_0 + b.y * t.uv_1 + b.z * t.uv_2;
  a.color = vec4(1.0f);
  if ((t.flags & OT_ATTR_COLORS) != 0u) {
    a.color = b.x * unpack_color(t.color_01.xy) + b.y * unpack_color(t.color_01.zw) + b.z * unpack_color(t.color_2);
  }
  a.tangent = vec4(0.0f, 0.0f, 0.0f, 1.0f);
  if ((t.flags & OT_ATTR_TANGENTS) != 0u) {
    vec3 v = b.x * oct_decode(t.tangent_0) + b.y * oct_decode(t.tangent_1) + b.z * oct_decode(t.tangent_2);
    uint corner = b.x >= max(b.y, b.z) ? 0u : (b.y >= b.z ? 1u : 2u);  // the nearest corner's sign
    a.tangent = vec4(v, (t.flags & (1u << corner)) != 0u ? -1.0f : 1.0f);
  }
  Triangle tri = triangle_at(hit.prim);
  vec2 d1 = vec2(t.uv_1) - vec2(t.uv_0);
  vec2 d2 = vec2(t.uv_2) - vec2(t.uv_0);
  float uv_area = abs(d1.x * d2.y - d1.y * d2.x);
  a.uv_density = 0.5f * log2(uv_area / length(cross(tri.e1, tri.e2)));
  return a;
}

HitAttributes sphere_attributes(Hit hit, vec3 n_out) {
  float r = spheres[hit.prim - params.num_triangles].radius;
  float sin_theta = max(length(vec2(n_out.x, n_out.z)), 1e-3f);
  vec2 uv = vec2(0.5f + atan(n_out.x, -n_out.z) * (0.5f * OT_INV_PI), acos(clamp(n_out.y, -1.0f, 1.0f)) * OT_INV_PI);
  HitAttributes a;
  a.uv = vec4(uv, uv);
  a.color = vec4(1.0f);
  a.tangent = vec4(-n_out.z, 0.0f, n_out.x, -1.0f);
  // du = dphi / (2 pi) over r sin(theta) dphi, dv = dtheta / pi over r dtheta.
  a.uv_density = 0.5f * log2(1.0f / (2.0f * OT_PI * OT_PI * r * r * sin_theta));
  return a;
}

HitAttributes hit_attributes(Hit hit, vec3 n_out) {
  return is_triangle(hit.prim) ? triangle_attributes(hit) : sphere_attributes(hit, n_out);
}

// The level of detail of a ray cone of this width meeting the surface at cosine cos_hit.
float cone_lod(float width, float cos_hit, float uv_density) {
  return log2(max(width, 1e-20f) / max(abs(cos_hit), 1e-2f)) + uv_density;
}
