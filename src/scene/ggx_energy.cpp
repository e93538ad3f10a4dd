#include "scene/ggx_energy.h"

#include <algorithm>
#include <vector>

#include "scene/material_kernels.h"

namespace ot {
namespace {

// E(mu, alpha) = mean over visible normals of G2 / G1 where the reflection stays above,
// by the midpoint rule on 32 x 128 strata of the two uniform numbers; the second is taken
// as 1 - (1 - s)^2 of a uniform s, so the strata crowd where u.y -> 1, where the visible
// normals turn to the horizon and the reflection leaves the hemisphere (one plain stratum
// there is 3 % of the mass, half of it lost).
double directional_albedo(glsl::MicrofacetFunctions& f, float mu, float alpha) {
  const int n_phi = 32, n_s = 128;
  const glm::vec3 wo(std::sqrt(std::max(0.0f, 1.0f - mu * mu)), 0.0f, mu);
  double sum = 0.0;
  for (int j = 0; j < n_s; ++j) {
    double s = (j + 0.5) / n_s;
    float uy = static_cast<float>(1.0 - (1.0 - s) * (1.0 - s));
    double jacobian = 2.0 * (1.0 - s);
    for (int i = 0; i < n_phi; ++i) {
      glm::vec3 h = f.ggx_sample_vndf(wo, alpha, glm::vec2((float(i) + 0.5f) / n_phi, uy));
      glm::vec3 wi = 2.0f * glm::dot(wo, h) * h - wo;
      if (wi.z > 0.0f) sum += jacobian * double(f.ggx_g2(mu, wi.z, alpha) / f.ggx_g1(mu, alpha));
    }
  }
  return sum / (n_phi * n_s);
}

std::vector<float> build_table() {
  const int n = OT_GGX_ENERGY_N;
  glsl::MicrofacetFunctions f;
  std::vector<float> table(n * n + n);
  for (int a = 0; a < n; ++a) {
    float alpha = std::max(float(a) / (n - 1), 1e-3f);
    for (int m = 0; m < n; ++m) {
      table[a * n + m] = static_cast<float>(directional_albedo(f, std::max(float(m) / (n - 1), 1e-3f), alpha));
    }
    // E_avg = 2 int E(mu) mu dmu, by the midpoint rule on n intervals.
    double avg = 0.0;
    for (int k = 0; k < n; ++k) {
      float mu = (float(k) + 0.5f) / n;
      avg += 2.0 * directional_albedo(f, mu, alpha) * double(mu) / n;
    }
    table[n * n + a] = static_cast<float>(avg);
  }
  return table;
}

}  // namespace

std::span<const float> ggx_energy_table() {
  static const std::vector<float> table = build_table();
  return table;
}

}  // namespace ot
