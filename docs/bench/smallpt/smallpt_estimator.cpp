// smallpt's estimator, for measuring octrace against it (docs/bench/smallpt/README.md).
// smallpt (Kevin Beason, 2008) is not packaged by Debian or npm; this file is written anew
// from its published description, not copied: the same scene of nine spheres (walls of
// radius 1e5) in double precision, the same camera and 2x2 subpixels with a tent filter,
// cosine-weighted diffuse bounces without next-event estimation, Russian roulette by the
// largest albedo after five bounces, Schlick's Fresnel for glass with both branches traced
// in the first two bounces, glibc's erand48 per image row, OpenMP over rows. Unlike
// smallpt it writes linear radiance without clamping (a float PFM), takes a seed, and can
// stop paths after MAX_DEPTH scattering events (octrace's max_depth; 0: unlimited, as smallpt).
//
//   g++ -O3 -fopenmp smallpt_estimator.cpp -o smallpt_estimator
//   smallpt_estimator WIDTH HEIGHT SPP SEED MAX_DEPTH OUT.pfm   (SPP: a multiple of 4)
// prints the seconds spent rendering.
#include <omp.h>
#include <stdlib.h>

#include <cmath>
#include <cstdio>
#include <vector>

namespace {

struct V {
  double x = 0, y = 0, z = 0;
  V operator+(const V& b) const { return {x + b.x, y + b.y, z + b.z}; }
  V operator-(const V& b) const { return {x - b.x, y - b.y, z - b.z}; }
  V operator*(double s) const { return {x * s, y * s, z * s}; }
  V mul(const V& b) const { return {x * b.x, y * b.y, z * b.z}; }
  double dot(const V& b) const { return x * b.x + y * b.y + z * b.z; }
  V cross(const V& b) const { return {y * b.z - z * b.y, z * b.x - x * b.z, x * b.y - y * b.x}; }
  V unit() const { return *this * (1.0 / std::sqrt(dot(*this))); }
};

enum class Kind { diffuse, mirror, glass };

struct Sphere {
  double radius;
  V centre, emission, albedo;
  Kind kind;
  // Distance along the unit direction d to the nearest hit beyond 1e-4, or 0.
  double hit(const V& o, const V& d) const {
    const V oc = centre - o;
    const double b = oc.dot(d), disc = b * b - oc.dot(oc) + radius * radius;
    if (disc < 0) return 0;
    const double root = std::sqrt(disc), eps = 1e-4;
    if (b - root > eps) return b - root;
    return b + root > eps ? b + root : 0;
  }
};

const Sphere kScene[] = {
    {1e5, {1e5 + 1, 40.8, 81.6}, {}, {.75, .25, .25}, Kind::diffuse},    // left
    {1e5, {-1e5 + 99, 40.8, 81.6}, {}, {.25, .25, .75}, Kind::diffuse},  // right
    {1e5, {50, 40.8, 1e5}, {}, {.75, .75, .75}, Kind::diffuse},          // back
    {1e5, {50, 40.8, -1e5 + 170}, {}, {}, Kind::diffuse},                // front (black)
    {1e5, {50, 1e5, 81.6}, {}, {.75, .75, .75}, Kind::diffuse},          // floor
    {1e5, {50, -1e5 + 81.6, 81.6}, {}, {.75, .75, .75}, Kind::diffuse},  // ceiling
    {16.5, {27, 16.5, 47}, {}, {.999, .999, .999}, Kind::mirror},
    {16.5, {73, 16.5, 78}, {}, {.999, .999, .999}, Kind::glass},
    {600, {50, 681.6 - .27, 81.6}, {12, 12, 12}, {}, Kind::diffuse},  // the light
};

int g_max_depth = 0;

V radiance(const V& o, const V& d, int depth, unsigned short* xi) {
  double t = 1e20;
  const Sphere* s = nullptr;
  for (const Sphere& c : kScene) {
    const double h = c.hit(o, d);
    if (h > 0 && h < t) t = h, s = &c;
  }
  if (!s) return {};
  const V x = o + d * t, n = (x - s->centre).unit(), nl = n.dot(d) < 0 ? n : n * -1;
  V f = s->albedo;
  ++depth;
  if (g_max_depth > 0 && depth > g_max_depth) return s->emission;
  if (depth > 5) {
    const double p = std::fmax(f.x, std::fmax(f.y, f.z));
    if (erand48(xi) >= p) return s->emission;
    f = f * (1 / p);
  }
  if (s->kind == Kind::diffuse) {
    const double phi = 2 * M_PI * erand48(xi), r2 = erand48(xi), r = std::sqrt(r2);
    const V w = nl, u = (std::fabs(w.x) > .1 ? V{0, 1, 0} : V{1, 0, 0}).cross(w).unit(), v = w.cross(u);
    const V dir = (u * (std::cos(phi) * r) + v * (std::sin(phi) * r) + w * std::sqrt(1 - r2)).unit();
    return s->emission + f.mul(radiance(x, dir, depth, xi));
  }
  const V reflected = d - n * (2 * n.dot(d));
  if (s->kind == Kind::mirror) return s->emission + f.mul(radiance(x, reflected, depth, xi));
  const bool entering = n.dot(nl) > 0;
  const double eta = entering ? 1 / 1.5 : 1.5, cos_i = d.dot(nl), cos2t = 1 - eta * eta * (1 - cos_i * cos_i);
  if (cos2t < 0) return s->emission + f.mul(radiance(x, reflected, depth, xi));  // total internal reflection
  const V refracted = (d * eta - n * ((entering ? 1 : -1) * (cos_i * eta + std::sqrt(cos2t)))).unit();
  const double r0 = (1.5 - 1) * (1.5 - 1) / ((1.5 + 1) * (1.5 + 1));
  const double c = 1 - (entering ? -cos_i : refracted.dot(n));
  const double fr = r0 + (1 - r0) * c * c * c * c * c, tr = 1 - fr;
  V in;
  if (depth > 2) {
    const double p = .25 + .5 * fr;
    in = erand48(xi) < p ? radiance(x, reflected, depth, xi) * (fr / p)
                         : radiance(x, refracted, depth, xi) * (tr / (1 - p));
  } else {
    in = radiance(x, reflected, depth, xi) * fr + radiance(x, refracted, depth, xi) * tr;
  }
  return s->emission + f.mul(in);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 7) {
    std::fprintf(stderr, "usage: %s WIDTH HEIGHT SPP SEED MAX_DEPTH OUT.pfm\n", argv[0]);
    return 2;
  }
  const int w = std::atoi(argv[1]), h = std::atoi(argv[2]), spp = std::atoi(argv[3]), seed = std::atoi(argv[4]);
  g_max_depth = std::atoi(argv[5]);
  if (w <= 0 || h <= 0 || spp < 4 || spp % 4 != 0) {
    std::fprintf(stderr, "%s: WIDTH and HEIGHT must be positive and SPP a positive multiple of 4\n", argv[0]);
    return 2;
  }
  FILE* out = std::fopen(argv[6], "wb");
  if (!out) {
    std::fprintf(stderr, "%s: cannot write %s\n", argv[0], argv[6]);
    return 1;
  }
  const V cam_o{50, 52, 295.6}, cam_d = V{0, -0.042612, -1}.unit();
  const V cx{w * .5135 / h, 0, 0}, cy = cx.cross(cam_d).unit() * .5135;
  std::vector<V> image(static_cast<size_t>(w) * h);
  const double start = omp_get_wtime();
#pragma omp parallel for schedule(dynamic, 1)
  for (int y = 0; y < h; ++y) {
    unsigned short xi[3] = {static_cast<unsigned short>(seed), static_cast<unsigned short>(seed >> 16),
                            static_cast<unsigned short>(y * y * y)};
    for (int x = 0; x < w; ++x) {
      V sum;
      for (int sy = 0; sy < 2; ++sy)
        for (int sx = 0; sx < 2; ++sx)
          for (int k = 0; k < spp / 4; ++k) {
            const double r1 = 2 * erand48(xi), r2 = 2 * erand48(xi);
            const double dx = r1 < 1 ? std::sqrt(r1) - 1 : 1 - std::sqrt(2 - r1);
            const double dy = r2 < 1 ? std::sqrt(r2) - 1 : 1 - std::sqrt(2 - r2);
            const V d = cx * (((sx + .5 + dx) / 2 + x) / w - .5) + cy * (((sy + .5 + dy) / 2 + y) / h - .5) + cam_d;
            sum = sum + radiance(cam_o + d * 140, d.unit(), 0, xi);
          }
      image[static_cast<size_t>(y) * w + x] = sum * (1.0 / spp);  // row y counts from the bottom
    }
  }
  std::printf("%.6f\n", omp_get_wtime() - start);
  std::fprintf(out, "PF\n%d %d\n-1.0\n", w, h);  // PFM rows go from the bottom up
  for (const V& p : image) {
    const float rgb[3] = {static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z)};
    std::fwrite(rgb, sizeof(float), 3, out);
  }
  return std::fclose(out) == 0 ? 0 : 1;
}
