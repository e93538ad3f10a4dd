#include "gpu_fixture.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

namespace ot::test {

gpu::HeadlessContext& gl() {
  static auto context = std::make_unique<gpu::HeadlessContext>(true);
  return *context;
}

GLuint link_compute(const std::string& src) {
  GLuint shader = glCreateShader(GL_COMPUTE_SHADER);
  const char* text = src.c_str();
  glShaderSource(shader, 1, &text, nullptr);
  glCompileShader(shader);
  GLint ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  char log[4096] = {};
  glGetShaderInfoLog(shader, sizeof(log), nullptr, log);
  EXPECT_TRUE(ok) << log;
  GLuint program = glCreateProgram();
  glAttachShader(program, shader);
  glLinkProgram(program);
  glDeleteShader(shader);
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  EXPECT_TRUE(ok);
  if (ok) return program;
  glDeleteProgram(program);
  return 0;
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
