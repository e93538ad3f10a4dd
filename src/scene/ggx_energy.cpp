#include "scene/ggx_energy.h"

#include <algorithm>
#include <vector>

#include "scene/material_kernels.h"

namespace ot {
namespace {

struct Albedo {
  double e = 0.0;   // of F = 1
  double e5 = 0.0;  // of F = (1 - wo.h)^5, Schlick's grazing term
};

// E(mu, alpha) = mean over visible normals of G2 / G1 where the reflection stays above
// (and E5 the same with the weight (1 - wo.h)^5),
// by the midpoint rule on 32 x 128 strata of the two uniform numbers; the second is taken
// as 1 - (1 - s)^2 of a uniform s, so the strata crowd where u.y -> 1, where the visible
// normals turn to the horizon and the reflection leaves the hemisphere (one plain stratum
// there is 3 % of the mass, half of it lost).
Albedo directional_albedo(glsl::MicrofacetFunctions& f, float mu, float alpha) {
  const int n_phi = 32, n_s = 128;
  const glm::vec3 wo(std::sqrt(std::max(0.0f, 1.0f - mu * mu)), 0.0f, mu);
  Albedo sum;
  for (int j = 0; j < n_s; ++j) {
    double s = (j + 0.5) / n_s;
    float uy = static_cast<float>(1.0 - (1.0 - s) * (1.0 - s));
    double jacobian = 2.0 * (1.0 - s);
    for (int i = 0; i < n_phi; ++i) {
      glm::vec3 h = f.ggx_sample_vndf(wo, alpha, glm::vec2((float(i) + 0.5f) / n_phi, uy));
      glm::vec3 wi = 2.0f * glm::dot(wo, h) * h - wo;
      if (wi.z <= 0.0f) continue;
      const double w = jacobian * double(f.ggx_g2(mu, wi.z, alpha) / f.ggx_g1(mu, alpha));
      const double m = std::clamp(1.0 - double(glm::dot(wo, h)), 0.0, 1.0);
      sum.e += w;
      sum.e5 += w * m * m * m * m * m;
    }
  }
  sum.e /= n_phi * n_s;
  sum.e5 /= n_phi * n_s;
  return sum;
}

std::vector<float> build_table() {
  const int n = OT_GGX_ENERGY_N;
  glsl::MicrofacetFunctions f;
  const int e5 = OT_GGX_ENERGY_E5;
  std::vector<float> table(2 * (n * n + n));
  for (int a = 0; a < n; ++a) {
    float alpha = std::max(float(a) / (n - 1), 1e-3f);
    for (int m = 0; m < n; ++m) {
      const Albedo e = directional_albedo(f, std::max(float(m) / (n - 1), 1e-3f), alpha);
      table[a * n + m] = static_cast<float>(e.e);
      table[e5 + a * n + m] = static_cast<float>(e.e5);
    }
    // E_avg = 2 int E(mu) mu dmu, by the midpoint rule on n intervals.
    Albedo avg;
    for (int k = 0; k < n; ++k) {
      float mu = (float(k) + 0.5f) / n;
      const Albedo e = directional_albedo(f, mu, alpha);
      avg.e += 2.0 * e.e * double(mu) / n;
      avg.e5 += 2.0 * e.e5 * double(mu) / n;
    }
    table[n * n + a] = static_cast<float>(avg.e);
    table[e5 + n * n + a] = static_cast<float>(avg.e5);
  }
  return table;
}

}  // namespace

std::span<const float> ggx_energy_table() {
  static const std::vector<float> table = build_table();
  return table;
}

}  // namespace ot
