// The display pass: resolve (display_resolve.comp) turns the renderer's accumulation into
// an 8-bit image of the same size, tone mapped as chosen, with the selected object
// highlighted; present (display.vert + display.frag) scales that image to a rectangle of
// the bound framebuffer. Only the rows the tracer touched are resolved again each frame,
// so showing the picture costs little more than the pixels traced; any other change
// (settings, size, the kept image, a reset) resolves everything once.
// Before a reset the viewer keeps the image so far: pixels the new accumulation has not
// reached yet show that kept image, scaled to fit.
#pragma once
#include <epoxy/gl.h>

#include <cstdint>

#include "gpu/buffer.h"
#include "gpu/context.h"
#include "gpu/program.h"
#include "image/image.h"
#include "shaders/layout.h"

namespace ot::viewer {

struct DisplaySettings {
  ToneMap curve = ToneMap::Clamp;
  float exposure = 0.0f;
  std::uint32_t selected = OT_NO_OBJECT;
  bool spp_view = false;  // each pixel's sample count (spp_view.glsl) instead of its colour
  int spp_max = 1;        // the count the view shows red
  bool operator==(const DisplaySettings&) const = default;
};

struct Viewport {
  int x = 0, y = 0, width = 0, height = 0;  // framebuffer pixels, y up
};

class Display {
public:
  explicit Display(const gpu::GlInfo& gl);
  ~Display();
  Display(const Display&) = delete;
  Display& operator=(const Display&) = delete;

  // Keeps a copy of `accum` (width x height pixels; rgb sum, count) to show until new
  // samples replace it.
  void keep(const gpu::Buffer& accum, int width, int height);
  void forget();
  bool has_kept() const { return kept_width_ > 0; }
  // The next resolve covers the whole image (after the accumulation was cleared).
  void invalidate() { stale_ = true; }

  // Resolves rows [row_begin, row_end) of the width x height accumulation (y down) and the
  // row on either side (whose outline depends on them), or all of it where anything but
  // those rows' samples changed. `ids` holds one object id per pixel, or is smaller (no
  // highlight then).
  void resolve(const gpu::Buffer& accum, const gpu::Buffer& ids, int width, int height, int row_begin, int row_end,
               const DisplaySettings& settings);
  // Draws the resolved image scaled to the viewport of the bound draw framebuffer.
  void present(const Viewport& viewport);

private:
  const gpu::GlInfo& gl_;
  gpu::Program resolve_, present_;
  GLuint vao_ = 0, texture_ = 0;
  int width_ = 0, height_ = 0;  // the texture's
  gpu::Buffer kept_;
  int kept_width_ = 0, kept_height_ = 0;
  bool stale_ = true;
  DisplaySettings settings_;
};

}  // namespace ot::viewer
