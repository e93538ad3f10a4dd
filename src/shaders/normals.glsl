// Unit vectors stored in 32 bits: octahedral mapping into two snorm16 (Cigolle et al. 2014).
// Shared by GLSL and C++ (the CPU encodes vertex normals, the GPU decodes them).

float sign_not_zero(float x) { return x >= 0.0f ? 1.0f : -1.0f; }

uint oct_encode(vec3 n) {
  float l1 = abs(n.x) + abs(n.y) + abs(n.z);
  vec2 p = vec2(n.x, n.y) / l1;
  if (n.z < 0.0f) {
    p = vec2((1.0f - abs(p.y)) * sign_not_zero(p.x), (1.0f - abs(p.x)) * sign_not_zero(p.y));
  }
  return packSnorm2x16(p);
}

vec3 oct_decode(uint packed_normal) {
  vec2 e = unpackSnorm2x16(packed_normal);
  vec3 v = vec3(e.x, e.y, 1.0f - abs(e.x) - abs(e.y));
  if (v.z < 0.0f) {
    v = vec3((1.0f - abs(e.y)) * sign_not_zero(e.x), (1.0f - abs(e.x)) * sign_not_zero(e.y), v.z);
  }
  return normalize(v);
}
