#include "bench/image_metrics.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace ot::bench {
namespace {

void check_sizes(const Image& a, const Image& b) {
  if (a.width != b.width || a.height != b.height)
    throw Error(fmt::format("images of {}x{} and {}x{} cannot be compared", a.width, a.height, b.width, b.height));
}

template <typename F>
double channel_mean(const Image& x, const Image& ref, F term) {
  check_sizes(x, ref);
  double sum = 0.0;
  for (std::size_t i = 0; i < x.pixels.size(); ++i)
    for (int c = 0; c < 3; ++c) sum += term(double(x.pixels[i][c]), double(ref.pixels[i][c]));
  return x.pixels.empty() ? 0.0 : sum / (3.0 * double(x.pixels.size()));
}

double block_mean(const Image& img, int x0, int y0, int block) {
  double sum = 0.0;
  int n = 0;
  for (int y = y0; y < std::min(y0 + block, img.height); ++y)
    for (int x = x0; x < std::min(x0 + block, img.width); ++x, ++n) {
      const vec3& p = img.at(x, y);
      sum += (double(p.x) + double(p.y) + double(p.z)) / 3.0;
    }
  return n > 0 ? sum / n : 0.0;
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * double(v.size())))];
}

}  // namespace

double rel_mse(const Image& x, const Image& ref) {
  return channel_mean(x, ref, [](double a, double r) { return (a - r) * (a - r) / (r * r + 0.01); });
}

double mse(const Image& x, const Image& ref) {
  return channel_mean(x, ref, [](double a, double r) { return (a - r) * (a - r); });
}

Agreement block_agreement(const Image& a, const Image& b, int block) {
  check_sizes(a, b);
  std::vector<double> diffs, magnitudes;
  for (int y = 0; y < a.height; y += block) {
    for (int x = 0; x < a.width; x += block) {
      const double ma = block_mean(a, x, y, block), mb = block_mean(b, x, y, block);
      if (std::max(ma, mb) <= 1e-3) continue;
      diffs.push_back((ma - mb) / (0.5 * (ma + mb)));
      magnitudes.push_back(std::abs(diffs.back()));
    }
  }
  Agreement g;
  g.blocks = static_cast<int>(diffs.size());
  g.median = percentile(magnitudes, 0.5);
  g.p95 = percentile(magnitudes, 0.95);
  for (double d : diffs) g.mean += d / std::max<double>(1.0, double(diffs.size()));
  return g;
}

Image mean_image(const Image& a, const Image& b) {
  check_sizes(a, b);
  Image m(a.width, a.height);
  for (std::size_t i = 0; i < m.pixels.size(); ++i) m.pixels[i] = 0.5f * (a.pixels[i] + b.pixels[i]);
  return m;
}

}  // namespace ot::bench
