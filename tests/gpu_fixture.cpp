#include "gpu_fixture.h"

#include <cmath>
#include <memory>

namespace ot::test {

gpu::HeadlessContext& gl() {
  static auto context = std::make_unique<gpu::HeadlessContext>(true);
  return *context;
}

Image render(Scene& scene, AccelKind accel, int spp, RenderCounters* counters, SamplerKind sampler) {
  RendererOptions options;
  options.accel = accel;
  options.sampler = sampler;
  options.tile = 32;
  Renderer r(gl().info(), scene, options);
  for (int i = 0; i < spp; ++i) r.render_pass();
  if (counters) *counters = r.counters();
  return r.image();
}

Stats region_stats(const Image& img, int x0, int y0, int x1, int y1) {
  double sum = 0.0, sum2 = 0.0;
  int n = 0;
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) {
      vec3 c = img.at(x, y);
      double v = (static_cast<double>(c.x) + static_cast<double>(c.y) + static_cast<double>(c.z)) / 3.0;
      sum += v;
      sum2 += v * v;
      ++n;
    }
  }
  Stats s;
  s.mean = sum / n;
  double var = std::max(0.0, sum2 / n - s.mean * s.mean);
  s.standard_error = std::sqrt(var / std::max(1, n - 1));
  return s;
}

}  // namespace ot::test
