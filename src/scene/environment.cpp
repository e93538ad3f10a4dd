// Builds the environment map's radiance and CDF arrays (environment.h). The CDFs are summed
// in double and end at exactly 1; a row without light gets a uniform CDF (it is never
// picked: its marginal interval is empty).
#include "scene/environment.h"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "core/error.h"

namespace ot {
namespace {

double luminance(vec3 c) { return 0.2126 * double(c.x) + 0.7152 * double(c.y) + 0.0722 * double(c.z); }

// Radiance as stored: non-finite texels are an error; small negative ones (ringing from
// filtering, common in EXR files) become 0.
vec3 checked_texel(const Image& image, int x, int y, const std::string& name) {
  vec3 c = image.at(x, y);
  if (!std::isfinite(c.x) || !std::isfinite(c.y) || !std::isfinite(c.z)) {
    throw Error(name, fmt::format("environment texel ({}, {}) is not a finite radiance", x, y));
  }
  return glm::max(c, vec3(0.0f));
}

// Appends a CDF of `weights` (width + 1 values from 0 to 1); returns the weights' sum.
double append_cdf(std::vector<float>& out, const std::vector<double>& weights) {
  double total = 0.0;
  for (double w : weights) total += w;
  out.push_back(0.0f);
  double run = 0.0;
  for (std::size_t i = 0; i < weights.size(); ++i) {
    run += weights[i];
    bool last = i + 1 == weights.size();
    double value = total > 0.0 ? run / total : double(i + 1) / double(weights.size());
    out.push_back(last ? 1.0f : static_cast<float>(value));
  }
  return total;
}

}  // namespace

EnvironmentMap build_environment(const Image& image, float intensity, float rotate_deg, const std::string& name,
                                 std::size_t max_bytes) {
  if (image.width <= 0 || image.height <= 0) throw Error(name, "environment map is empty");
  if (!std::isfinite(intensity) || intensity < 0.0f) throw Error(name, "environment intensity must be finite and >= 0");
  if (!std::isfinite(rotate_deg)) throw Error(name, "environment rotation must be finite");
  const std::size_t w = static_cast<std::size_t>(image.width), h = static_cast<std::size_t>(image.height);
  const std::size_t floats = 3 * w * h + (h + 1) + h * (w + 1);
  const std::size_t bytes = sizeof(gpu::EnvironmentParams) + floats * sizeof(float);
  if (bytes > max_bytes || floats > 0xffffffffu) {
    throw Error(name, fmt::format("environment map {}x{} needs {} MiB, more than the limit of {} MiB", w, h,
                                  bytes >> 20, max_bytes >> 20));
  }
  EnvironmentMap env;
  env.data.reserve(floats);
  std::vector<std::vector<double>> rows(h, std::vector<double>(w));
  std::vector<double> row_sums(h);
  for (std::size_t y = 0; y < h; ++y) {
    double sin_row = std::sin(std::numbers::pi * (double(y) + 0.5) / double(h));
    for (std::size_t x = 0; x < w; ++x) {
      vec3 c = checked_texel(image, static_cast<int>(x), static_cast<int>(y), name);
      env.data.insert(env.data.end(), {c.x, c.y, c.z});
      rows[y][x] = luminance(c) * sin_row;
    }
  }
  std::vector<float> conditional;
  conditional.reserve(h * (w + 1));
  for (std::size_t y = 0; y < h; ++y) row_sums[y] = append_cdf(conditional, rows[y]);
  env.params.marginal_offset = static_cast<uint32_t>(env.data.size());
  double total = append_cdf(env.data, row_sums);
  env.params.conditional_offset = static_cast<uint32_t>(env.data.size());
  env.data.insert(env.data.end(), conditional.begin(), conditional.end());
  env.params.width = static_cast<uint32_t>(w);
  env.params.height = static_cast<uint32_t>(h);
  set_environment_light(env.params, intensity, rotate_deg);
  // The mean of luminance x sin(theta) over the texels normalises the density on (u, v).
  double mean = total / double(w * h);
  env.params.inv_integral = mean > 0.0 ? static_cast<float>(1.0 / mean) : 0.0f;
  return env;
}

void set_environment_light(gpu::EnvironmentParams& params, float intensity, float rotate_deg) {
  params.intensity = intensity;
  double a = double(rotate_deg) * std::numbers::pi / 180.0;
  params.cos_rotation = static_cast<float>(std::cos(a));
  params.sin_rotation = static_cast<float>(std::sin(a));
}

EnvironmentMap load_environment(const std::filesystem::path& file, float intensity, float rotate_deg,
                                std::size_t max_bytes) {
  if (!std::filesystem::is_regular_file(file)) throw Error(file.string(), "no such environment map file");
  return build_environment(read_image(file), intensity, rotate_deg, file.string(), max_bytes);
}

}  // namespace ot
