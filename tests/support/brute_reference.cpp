#include "support/brute_reference.h"

#include <algorithm>
#include <cstring>
#include <thread>

#include "shaders/kernels.h"

namespace ot::test {
namespace {

struct Best {
  float t;
  std::uint32_t prim;
  float u, v;
};

// Eight triangles at a time with GCC's vector extensions: each operation is the scalar
// IEEE operation of intersect_triangle, lane by lane, in the same order (glm's cross, and
// dot as (x + y) + z). The acceptance tests keep the scalar code's form, including what
// it does with NaN: !(u < 0 || u > 1), !(v < 0 || u + v > 1), t > tmin && t <= tmax.
using v8f = float __attribute__((vector_size(32)));
using v8i = int __attribute__((vector_size(32)));

// Everything below is inlined into scan_avx2 or scan_default, so no vector crosses a call.
#pragma GCC diagnostic ignored "-Wpsabi"

__attribute__((always_inline)) inline v8f load8(const float* p) {
  v8f v;
  std::memcpy(&v, p, sizeof(v));
  return v;
}

__attribute__((always_inline)) inline void scan(const float* v0x, const float* v0y, const float* v0z, const float* e1x,
                                                const float* e1y, const float* e1z, const float* e2x, const float* e2y,
                                                const float* e2z, std::size_t n, vec3 o, vec3 d, float tmin,
                                                Best& best) {
  for (std::size_t base = 0; base < n; base += 8) {
    v8f ax = load8(e1x + base), ay = load8(e1y + base), az = load8(e1z + base);
    v8f bx = load8(e2x + base), by = load8(e2y + base), bz = load8(e2z + base);
    v8f px = d.y * bz - by * d.z;
    v8f py = d.z * bx - bz * d.x;
    v8f pz = d.x * by - bx * d.y;
    v8f det = (ax * px + ay * py) + az * pz;
    v8f inv_det = 1.0f / det;
    v8f sx = o.x - load8(v0x + base), sy = o.y - load8(v0y + base), sz = o.z - load8(v0z + base);
    v8f u = ((sx * px + sy * py) + sz * pz) * inv_det;
    v8f qx = sy * az - ay * sz;
    v8f qy = sz * ax - az * sx;
    v8f qz = sx * ay - ax * sy;
    v8f v = ((d.x * qx + d.y * qy) + d.z * qz) * inv_det;
    v8f t = ((bx * qx + by * qy) + bz * qz) * inv_det;
    v8f uv_sum = u + v;
    v8i ok = (det != 0.0f) & ~((u < 0.0f) | (u > 1.0f)) & ~((v < 0.0f) | (uv_sum > 1.0f)) & (t > tmin) & (t <= best.t);
    int any = 0;
    for (int l = 0; l < 8; ++l) any |= ok[l];
    if (!any) continue;
    for (int l = 0; l < 8; ++l) {
      if (ok[l] && (t[l] < best.t || base + l < best.prim))
        best = {t[l], static_cast<std::uint32_t>(base + l), u[l], v[l]};
    }
  }
}

__attribute__((target("avx2"))) void scan_avx2(const float* a, const float* b, const float* c, const float* e,
                                               const float* f, const float* g, const float* h, const float* i,
                                               const float* j, std::size_t n, vec3 o, vec3 d, float tmin, Best& best) {
  scan(a, b, c, e, f, g, h, i, j, n, o, d, tmin, best);
}

void scan_default(const float* a, const float* b, const float* c, const float* e, const float* f, const float* g,
                  const float* h, const float* i, const float* j, std::size_t n, vec3 o, vec3 d, float tmin,
                  Best& best) {
  scan(a, b, c, e, f, g, h, i, j, n, o, d, tmin, best);
}

}  // namespace

BruteReference::BruteReference(const GpuScene& scene) : scene_(scene) {
  std::size_t n = (scene.triangles.size() + 7) / 8 * 8;
  for (auto* v : {&v0x_, &v0y_, &v0z_, &e1x_, &e1y_, &e1z_, &e2x_, &e2y_, &e2z_}) v->assign(n, 0.0f);
  for (std::size_t i = 0; i < scene.triangles.size(); ++i) {
    const gpu::Triangle& t = scene.triangles[i];
    v0x_[i] = t.v0.x, v0y_[i] = t.v0.y, v0z_[i] = t.v0.z;
    e1x_[i] = t.e1.x, e1y_[i] = t.e1.y, e1z_[i] = t.e1.z;
    e2x_[i] = t.e2.x, e2y_[i] = t.e2.y, e2z_[i] = t.e2.z;
  }
}

gpu::HitRecord BruteReference::closest(const gpu::RayQuery& r) const {
  static const bool avx2 = __builtin_cpu_supports("avx2");
  Best best{r.tmax, OT_NO_PRIM, 0.0f, 0.0f};
  auto scan_fn = avx2 ? scan_avx2 : scan_default;
  scan_fn(v0x_.data(), v0y_.data(), v0z_.data(), e1x_.data(), e1y_.data(), e1z_.data(), e2x_.data(), e2y_.data(),
          e2z_.data(), v0x_.size(), r.origin, r.dir, r.tmin, best);
  // Padding lanes are unhittable (zero edges); spheres go through the shared code.
  glsl::SceneKernel k;
  k.triangles = scene_.triangles;
  k.spheres = scene_.spheres;
  k.params.num_triangles = static_cast<std::uint32_t>(scene_.triangles.size());
  k.params.num_spheres = static_cast<std::uint32_t>(scene_.spheres.size());
  glsl::SceneKernel::Hit hit{best.t, best.prim, vec2(best.u, best.v)};
  for (std::uint32_t s = 0; s < scene_.spheres.size(); ++s) {
    k.consider_sphere(s, r.origin, r.dir, r.tmin, hit);
  }
  return {hit.t, hit.prim, hit.uv.x, hit.uv.y};
}

std::vector<gpu::HitRecord> BruteReference::closest_all(const std::vector<gpu::RayQuery>& rays) const {
  std::vector<gpu::HitRecord> out(rays.size());
  unsigned n = std::max(1u, std::thread::hardware_concurrency());
  std::vector<std::thread> threads;
  for (unsigned t = 0; t < n; ++t) {
    threads.emplace_back([&, t] {
      for (std::size_t i = t; i < rays.size(); i += n) out[i] = closest(rays[i]);
    });
  }
  for (auto& th : threads) th.join();
  return out;
}

}  // namespace ot::test
