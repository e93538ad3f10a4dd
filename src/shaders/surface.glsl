// What the integrator needs to know about the point a ray hit (GLSL only).

struct Surface {
  vec3 p;         // position
  vec3 ng;        // geometric normal, on the side the ray came from
  vec3 ns;        // shading normal, on the same side as ng
  vec3 n_out;     // geometric normal on the primitive's front (outside) side
  bool front;     // the ray hit the front side (triangles: (v1-v0)x(v2-v0); spheres: outside)
  uint material;
  uint object;
};

Surface surface_at(Hit hit, vec3 o, vec3 d) {
  Surface s;
  if (is_triangle(hit.prim)) {
    Triangle tri = triangle_at(hit.prim);
    s.p = tri.v0 + hit.uv.x * tri.e1 + hit.uv.y * tri.e2;
    s.n_out = normalize(cross(tri.e1, tri.e2));
    s.material = tri.material;
    s.object = tri.object;
    s.front = dot(s.n_out, d) < 0.0f;
    s.ng = s.front ? s.n_out : -s.n_out;
    s.ns = s.ng;
    if ((tri.flags & OT_TRI_HAS_NORMALS) != 0u) {
      TriangleNormals tn = normals[hit.prim];
      vec3 n = (1.0f - hit.uv.x - hit.uv.y) * oct_decode(tn.n0) + hit.uv.x * oct_decode(tn.n1) +
               hit.uv.y * oct_decode(tn.n2);
      float len = length(n);
      if (len > 0.0f) {
        n /= len;
        s.ns = dot(n, s.ng) < 0.0f ? -n : n;
      }
    }
  } else {
    Sphere sph = spheres[hit.prim - params.num_triangles];
    vec3 n = normalize(o + hit.t * d - sph.center);
    s.p = sph.center + sph.radius * n;  // back onto the surface
    s.n_out = n;
    s.material = sph.material;
    s.object = sph.object;
    s.front = dot(n, d) < 0.0f;
    s.ng = s.front ? n : -n;
    s.ns = s.ng;
  }
  return s;
}
