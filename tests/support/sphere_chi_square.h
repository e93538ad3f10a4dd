// A chi-square test of a direction sampler against its solid-angle density, as the
// material and environment tests use it: samples are counted in a (theta, phi) grid about
// +z, the density is integrated over each cell by a fine midpoint rule, failed samples
// (pdf 0) count in one more cell whose expected mass is what the density leaves of 1, and
// cells expecting fewer than 5 samples are pooled (as pbrt-v3's tests do). The critical
// value is the Wilson-Hilferty approximation of the chi-square quantile at p = 1e-5.
#pragma once
#include <cmath>
#include <functional>
#include <optional>
#include <random>
#include <vector>

#include <glm/glm.hpp>

namespace ot::test {

struct ChiSquareResult {
  double chi2 = 0.0;
  int dof = 0;
  double critical = 0.0;
  double density_integral = 0.0;  // of the density over the sphere
};

// Uniform numbers in [0, 1) for the samplers, reproducible.
class Uniforms {
public:
  explicit Uniforms(unsigned seed) : gen_(seed) {}
  float next() { return std::min(static_cast<float>(dist_(gen_)), 0x1.fffffep-1f); }
  glm::vec2 next2() { return {next(), next()}; }
  glm::vec3 next3() { return {next(), next(), next()}; }

private:
  std::mt19937_64 gen_;
  std::uniform_real_distribution<double> dist_{0.0, 1.0};
};

// Chi-square of counts against expected fractions (of `samples`), cells expecting fewer
// than 5 pooled; many samples where nothing is expected fail outright.
inline ChiSquareResult pooled_chi_square(const std::vector<double>& observed, const std::vector<double>& expected,
                                         int samples) {
  ChiSquareResult r;
  double pooled_o = 0.0, pooled_e = 0.0;
  int used = 0;
  for (std::size_t c = 0; c < observed.size(); ++c) {
    double e = expected[c] * samples;
    if (e < 5.0) {
      pooled_o += observed[c];
      pooled_e += e;
      continue;
    }
    r.chi2 += (observed[c] - e) * (observed[c] - e) / e;
    ++used;
  }
  if (pooled_e >= 5.0) {
    r.chi2 += (pooled_o - pooled_e) * (pooled_o - pooled_e) / pooled_e;
    ++used;
  } else if (pooled_o > 20.0) {
    r.chi2 += 1e9;
  }
  r.dof = std::max(1, used - 1);
  const double k = r.dof, z = 4.265;  // the normal quantile at 1 - 1e-5
  r.critical = k * std::pow(1.0 - 2.0 / (9.0 * k) + z * std::sqrt(2.0 / (9.0 * k)), 3.0);
  return r;
}

// sample: a direction or nothing (a failed sample); pdf: its density per solid angle.
inline ChiSquareResult sphere_chi_square(const std::function<std::optional<glm::vec3>(Uniforms&)>& sample,
                                         const std::function<double(glm::vec3)>& pdf, int samples, int n_theta = 40,
                                         int n_phi = 80, int sub = 10, unsigned seed = 1) {
  const int cells = n_theta * n_phi;
  std::vector<double> observed(cells + 1, 0.0), expected(cells + 1, 0.0);
  const double dt = M_PI / n_theta, dp = 2.0 * M_PI / n_phi;
  ChiSquareResult r;
  for (int t = 0; t < n_theta; ++t) {
    for (int p = 0; p < n_phi; ++p) {
      double sum = 0.0;
      for (int i = 0; i < sub; ++i) {
        double theta = (t + (i + 0.5) / sub) * dt;
        for (int j = 0; j < sub; ++j) {
          double phi = (p + (j + 0.5) / sub) * dp;
          glm::vec3 d(static_cast<float>(std::sin(theta) * std::cos(phi)),
                      static_cast<float>(std::sin(theta) * std::sin(phi)), static_cast<float>(std::cos(theta)));
          sum += pdf(d) * std::sin(theta);
        }
      }
      expected[t * n_phi + p] = sum * dt * dp / (sub * sub);
      r.density_integral += expected[t * n_phi + p];
    }
  }
  expected[cells] = std::max(0.0, 1.0 - r.density_integral);
  Uniforms u(seed);
  for (int s = 0; s < samples; ++s) {
    std::optional<glm::vec3> d = sample(u);
    if (!d) {
      observed[cells] += 1.0;
      continue;
    }
    glm::vec3 v = glm::normalize(*d);
    double theta = std::acos(std::clamp(static_cast<double>(v.z), -1.0, 1.0));
    double phi = std::atan2(static_cast<double>(v.y), static_cast<double>(v.x));
    if (phi < 0.0) phi += 2.0 * M_PI;
    int t = std::min(n_theta - 1, static_cast<int>(theta / dt)), p = std::min(n_phi - 1, static_cast<int>(phi / dp));
    observed[t * n_phi + p] += 1.0;
  }
  ChiSquareResult pooled = pooled_chi_square(observed, expected, samples);
  pooled.density_integral = r.density_integral;
  return pooled;
}

}  // namespace ot::test
