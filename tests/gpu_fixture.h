// One headless OpenGL context for the whole GPU test binary, and small render helpers.
#pragma once
#include <epoxy/gl.h>

#include <string>

#include "gpu/context.h"
#include "render/renderer.h"

namespace ot::test {

gpu::HeadlessContext& gl();

// Compiles and links a compute shader from source; 0 (and a test failure with the driver's
// log) if the driver refuses it.
GLuint link_compute(const std::string& src);

// Renders `spp` passes of scene with the accelerator and sampler; returns the mean image.
Image render(Scene& scene, AccelKind accel, int spp, RenderCounters* counters = nullptr,
             SamplerKind sampler = SamplerKind::Sobol);

struct Stats {
  double mean = 0.0;
  double standard_error = 0.0;  // of the mean, from the spread of pixel values
};
// Statistics of the luminance-free channel average over the pixels in [x0, x1) x [y0, y1).
Stats region_stats(const Image& img, int x0, int y0, int x1, int y1);

}  // namespace ot::test
