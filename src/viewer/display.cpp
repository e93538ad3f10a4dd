#include "viewer/display.h"

#include <algorithm>

namespace ot::viewer {

static_assert(static_cast<int>(ToneMap::Clamp) == 0 && static_cast<int>(ToneMap::Aces) == 1 &&
                  static_cast<int>(ToneMap::Reinhard) == 2,
              "tonemap.glsl numbers the curves in this order");

Display::Display(const gpu::GlInfo& gl)
    : gl_(gl),
      resolve_("display_resolve.comp", {}),
      present_("display.vert", "display.frag", {}),
      kept_("kept image", 0, nullptr, gl) {
  glGenVertexArrays(1, &vao_);
  gpu::check_gl("display pass set-up");
}

Display::~Display() {
  if (texture_) glDeleteTextures(1, &texture_);
  if (vao_) glDeleteVertexArrays(1, &vao_);
}

void Display::keep(const gpu::Buffer& accum, int width, int height) {
  const std::size_t bytes = static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * sizeof(vec4);
  if (bytes == 0 || accum.bytes() < bytes) return;
  if (kept_.bytes() != bytes) kept_ = gpu::Buffer("kept image", bytes, nullptr, gl_);
  glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT | GL_SHADER_STORAGE_BARRIER_BIT);
  glBindBuffer(GL_COPY_READ_BUFFER, accum.id());
  glBindBuffer(GL_COPY_WRITE_BUFFER, kept_.id());
  glCopyBufferSubData(GL_COPY_READ_BUFFER, GL_COPY_WRITE_BUFFER, 0, 0, static_cast<GLsizeiptr>(bytes));
  glBindBuffer(GL_COPY_READ_BUFFER, 0);
  glBindBuffer(GL_COPY_WRITE_BUFFER, 0);
  kept_width_ = width;
  kept_height_ = height;
  stale_ = true;
}

void Display::forget() {
  kept_width_ = kept_height_ = 0;
  stale_ = true;
}

void Display::resolve(const gpu::Buffer& accum, const gpu::Buffer& ids, int width, int height, int row_begin,
                      int row_end, const DisplaySettings& s) {
  if (width <= 0 || height <= 0) return;
  if (width != width_ || height != height_) {
    if (texture_) glDeleteTextures(1, &texture_);
    glGenTextures(1, &texture_);
    glBindTexture(GL_TEXTURE_2D, texture_);
    glTexStorage2D(GL_TEXTURE_2D, 1, GL_RGBA8, width, height);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glBindTexture(GL_TEXTURE_2D, 0);
    width_ = width;
    height_ = height;
    stale_ = true;
  }
  if (!(s == settings_)) stale_ = true;
  if (stale_) {
    row_begin = 0;
    row_end = height;
  }
  // One row more on each side: the outline of a pixel depends on its neighbours' ids.
  if (row_end > row_begin) {
    row_begin -= 1;
    row_end += 1;
  }
  row_begin = std::clamp(row_begin, 0, height);
  row_end = std::clamp(row_end, row_begin, height);
  if (row_end == row_begin) return;
  const std::size_t pixels = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  // The compute passes wrote the buffers read here.
  glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT);
  resolve_.use();
  glUniform2i(resolve_.uniform("u_origin"), 0, row_begin);
  glUniform1i(resolve_.uniform("u_row_end"), row_end);
  glUniform2i(resolve_.uniform("u_live_size"), width, height);
  glUniform2i(resolve_.uniform("u_kept_size"), kept_width_, kept_height_);
  glUniform1ui(resolve_.uniform("u_curve"), static_cast<GLuint>(s.curve));
  glUniform1f(resolve_.uniform("u_exposure"), s.exposure);
  glUniform1ui(resolve_.uniform("u_selected"), s.selected);
  glUniform1ui(resolve_.uniform("u_has_ids"), ids.bytes() >= pixels * sizeof(std::uint32_t) ? 1u : 0u);
  glUniform1ui(resolve_.uniform("u_spp_view"), s.spp_view ? 1u : 0u);
  glUniform1f(resolve_.uniform("u_spp_max"), static_cast<float>(s.spp_max));
  accum.bind(0);
  ids.bind(1);
  kept_.bind(2);
  glBindImageTexture(0, texture_, 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_RGBA8);
  glDispatchCompute(static_cast<GLuint>((width + 7) / 8), static_cast<GLuint>((row_end - row_begin + 7) / 8), 1);
  glMemoryBarrier(GL_TEXTURE_FETCH_BARRIER_BIT);
  glUseProgram(0);
  settings_ = s;
  stale_ = false;
}

void Display::present(const Viewport& vp) {
  if (vp.width <= 0 || vp.height <= 0 || !texture_) return;
  glViewport(vp.x, vp.y, vp.width, vp.height);
  glDisable(GL_BLEND);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_SCISSOR_TEST);
  glDisable(GL_CULL_FACE);
  present_.use();
  glUniform4i(present_.uniform("u_viewport"), vp.x, vp.y, vp.width, vp.height);
  glUniform1i(present_.uniform("u_image"), 0);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, texture_);
  glBindVertexArray(vao_);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glBindVertexArray(0);
  glBindTexture(GL_TEXTURE_2D, 0);
  glUseProgram(0);
}

}  // namespace ot::viewer
