// OpenGL contexts: headless through EGL (a GPU device first, Mesa's software device or
// the surfaceless platform as fallbacks), or a window's (GLFW, in the viewer). Both check
// for OpenGL 4.3 core with compute shaders and read the limits octrace respects.
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace ot::gpu {

struct GlInfo {
  std::string renderer;
  std::string vendor;
  std::string version;
  int major = 0;
  int minor = 0;
  std::int64_t max_ssbo_bytes = 0;             // GL_MAX_SHADER_STORAGE_BLOCK_SIZE
  std::int64_t max_texture_buffer_texels = 0;  // GL_MAX_TEXTURE_BUFFER_SIZE
  bool nvx_memory_info = false;                // GL_NVX_gpu_memory_info
  bool ati_meminfo = false;                    // GL_ATI_meminfo
};

// Reads GlInfo from the current context; throws ot::Error below OpenGL 4.3.
GlInfo query_gl_info();

// Debug output (KHR_debug, core in 4.3): driver messages of type error are kept; check_gl
// throws the first one. Without debug output, check_gl still reports glGetError.
void enable_gl_debug_output();
void check_gl(const char* where);

// Free GPU memory in MiB from NVX/ATI extensions, or -1 where the driver has neither.
double free_gpu_memory_mib(const GlInfo& info);

// Several may live at once: an EGL display is shared by the process and terminated only
// when its last context goes, and destroying the current one makes the context that was
// current before it current again.
class HeadlessContext {
public:
  explicit HeadlessContext(bool debug = false);
  ~HeadlessContext();
  HeadlessContext(const HeadlessContext&) = delete;
  HeadlessContext& operator=(const HeadlessContext&) = delete;

  const GlInfo& info() const { return info_; }
  const std::string& description() const { return description_; }  // which EGL display

private:
  void* display_ = nullptr;
  void* context_ = nullptr;
  void* surface_ = nullptr;
  // The context that was current before this one, made current again when this one goes:
  // a second context (a test's, a tool's) then leaves the first usable.
  void* previous_display_ = nullptr;
  void* previous_draw_ = nullptr;
  void* previous_read_ = nullptr;
  void* previous_context_ = nullptr;
  GlInfo info_;
  std::string description_;
};

}  // namespace ot::gpu
