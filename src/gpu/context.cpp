#include "gpu/context.h"

#include <epoxy/egl.h>
#include <epoxy/gl.h>
#include <fmt/format.h>

#include <cstring>
#include <map>
#include <mutex>

#include "core/error.h"

namespace ot::gpu {
namespace {

std::mutex g_debug_mutex;
std::string g_debug_error;

// EGL displays are per process and eglTerminate is not counted: the contexts on a display
// count its users, and only the last one terminates it.
std::mutex g_display_mutex;
std::map<EGLDisplay, int> g_display_users;

void add_display_user(EGLDisplay display) {
  std::lock_guard lock(g_display_mutex);
  ++g_display_users[display];
}

// Terminates the display unless a context still uses it.
void release_display(EGLDisplay display, bool was_user) {
  std::lock_guard lock(g_display_mutex);
  auto it = g_display_users.find(display);
  if (was_user && it != g_display_users.end() && --it->second == 0) it = g_display_users.erase(it);
  if (it == g_display_users.end()) eglTerminate(display);
}

void GLAPIENTRY on_debug_message(GLenum, GLenum type, GLuint, GLenum severity, GLsizei, const GLchar* message,
                                 const void*) {
  if (type == GL_DEBUG_TYPE_ERROR || severity == GL_DEBUG_SEVERITY_HIGH) {
    std::lock_guard lock(g_debug_mutex);
    if (g_debug_error.empty()) g_debug_error = message;
  }
  std::fprintf(stderr, "octrace: gl: %s\n", message);
}

bool has_extension(const char* list, const char* name) {
  if (!list) return false;
  std::size_t n = std::strlen(name);
  for (const char* p = std::strstr(list, name); p; p = std::strstr(p + 1, name)) {
    if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
  }
  return false;
}

struct Attempt {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
  EGLSurface surface = EGL_NO_SURFACE;
};

// Makes a 4.3 core context current on an initialised display; "" on success, else why not.
std::string make_context(EGLDisplay display, bool debug, Attempt& out) {
  if (!eglBindAPI(EGL_OPENGL_API)) return "no desktop OpenGL API";
  const char* ext = eglQueryString(display, EGL_EXTENSIONS);
  EGLConfig config = EGL_NO_CONFIG_KHR;
  bool need_surface = !has_extension(ext, "EGL_KHR_surfaceless_context");
  if (!has_extension(ext, "EGL_KHR_no_config_context") || need_surface) {
    const EGLint config_attribs[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
    EGLint count = 0;
    if (!eglChooseConfig(display, config_attribs, &config, 1, &count) || count == 0) return "no OpenGL config";
  }
  const EGLint context_attribs[] = {EGL_CONTEXT_MAJOR_VERSION,
                                    4,
                                    EGL_CONTEXT_MINOR_VERSION,
                                    3,
                                    EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                    EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                    EGL_CONTEXT_OPENGL_DEBUG,
                                    debug ? EGL_TRUE : EGL_FALSE,
                                    EGL_NONE};
  out.context = eglCreateContext(display, config, EGL_NO_CONTEXT, context_attribs);
  if (out.context == EGL_NO_CONTEXT) return fmt::format("no OpenGL 4.3 core context (EGL error 0x{:x})", eglGetError());
  if (need_surface) {
    const EGLint pbuffer_attribs[] = {EGL_WIDTH, 1, EGL_HEIGHT, 1, EGL_NONE};
    out.surface = eglCreatePbufferSurface(display, config, pbuffer_attribs);
  }
  if (!eglMakeCurrent(display, out.surface, out.surface, out.context)) {
    eglDestroyContext(display, out.context);
    out.context = EGL_NO_CONTEXT;
    return "could not make the context current";
  }
  out.display = display;
  return "";
}

std::string device_name(EGLDeviceEXT device, int index) {
  const char* ext = eglQueryDeviceStringEXT(device, EGL_EXTENSIONS);
  bool software = has_extension(ext, "EGL_MESA_device_software");
  return fmt::format("EGL device {}{}", index, software ? " (software)" : "");
}

}  // namespace

GlInfo query_gl_info() {
  GlInfo info;
  auto str = [](GLenum e) {
    const GLubyte* s = glGetString(e);
    return s ? std::string(reinterpret_cast<const char*>(s)) : std::string("?");
  };
  info.renderer = str(GL_RENDERER);
  info.vendor = str(GL_VENDOR);
  info.version = str(GL_VERSION);
  glGetIntegerv(GL_MAJOR_VERSION, &info.major);
  glGetIntegerv(GL_MINOR_VERSION, &info.minor);
  if (info.major < 4 || (info.major == 4 && info.minor < 3)) {
    throw Error(fmt::format("OpenGL {}.{} ({}) found; octrace needs OpenGL 4.3 core with compute shaders", info.major,
                            info.minor, info.renderer));
  }
  GLint64 max_ssbo = 0;
  glGetInteger64v(GL_MAX_SHADER_STORAGE_BLOCK_SIZE, &max_ssbo);
  info.max_ssbo_bytes = max_ssbo;
  GLint64 max_texels = 0;
  glGetInteger64v(GL_MAX_TEXTURE_BUFFER_SIZE, &max_texels);
  info.max_texture_buffer_texels = max_texels;
  info.nvx_memory_info = epoxy_has_gl_extension("GL_NVX_gpu_memory_info");
  info.ati_meminfo = epoxy_has_gl_extension("GL_ATI_meminfo");
  return info;
}

void enable_gl_debug_output() {
  glEnable(GL_DEBUG_OUTPUT);
  glEnable(GL_DEBUG_OUTPUT_SYNCHRONOUS);
  glDebugMessageCallback(on_debug_message, nullptr);
  glDebugMessageControl(GL_DONT_CARE, GL_DONT_CARE, GL_DEBUG_SEVERITY_NOTIFICATION, 0, nullptr, GL_FALSE);
}

void check_gl(const char* where) {
  {
    std::lock_guard lock(g_debug_mutex);
    if (!g_debug_error.empty()) {
      std::string message = std::move(g_debug_error);
      g_debug_error.clear();
      throw Error(fmt::format("OpenGL error during {}: {}", where, message));
    }
  }
  GLenum e = glGetError();
  if (e == GL_OUT_OF_MEMORY) throw Error(fmt::format("the GPU ran out of memory during {}", where));
  if (e != GL_NO_ERROR) throw Error(fmt::format("OpenGL error 0x{:x} during {}", e, where));
}

double free_gpu_memory_mib(const GlInfo& info) {
  GLint kib[4] = {0, 0, 0, 0};
  if (info.nvx_memory_info) {
    glGetIntegerv(0x9049 /* GPU_MEMORY_INFO_CURRENT_AVAILABLE_VIDMEM_NVX */, kib);
    return kib[0] / 1024.0;
  }
  if (info.ati_meminfo) {
    glGetIntegerv(0x87FB /* VBO_FREE_MEMORY_ATI */, kib);
    return kib[0] / 1024.0;
  }
  return -1.0;
}

HeadlessContext::HeadlessContext(bool debug) {
  previous_display_ = eglGetCurrentDisplay();
  previous_draw_ = eglGetCurrentSurface(EGL_DRAW);
  previous_read_ = eglGetCurrentSurface(EGL_READ);
  previous_context_ = eglGetCurrentContext();
  std::vector<std::string> tried;
  Attempt made;
  const char* client_ext = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  auto try_display = [&](EGLDisplay display, const std::string& name) {
    EGLint major = 0, minor = 0;
    if (display == EGL_NO_DISPLAY || !eglInitialize(display, &major, &minor)) {
      tried.push_back(name + ": cannot initialise");
      return false;
    }
    std::string why = make_context(display, debug, made);
    if (why.empty()) {
      description_ = name;
      return true;
    }
    tried.push_back(name + ": " + why);
    release_display(display, false);
    return false;
  };
  bool ok = false;
  if (has_extension(client_ext, "EGL_EXT_device_enumeration") && has_extension(client_ext, "EGL_EXT_platform_device")) {
    EGLDeviceEXT devices[16];
    EGLint count = 0;
    eglQueryDevicesEXT(16, devices, &count);
    // Hardware devices first, software ones after.
    for (int pass = 0; pass < 2 && !ok; ++pass) {
      for (EGLint i = 0; i < count && !ok; ++i) {
        bool software = has_extension(eglQueryDeviceStringEXT(devices[i], EGL_EXTENSIONS), "EGL_MESA_device_software");
        if (software != (pass == 1)) continue;
        ok = try_display(eglGetPlatformDisplayEXT(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr),
                         device_name(devices[i], i));
      }
    }
  }
  if (!ok && has_extension(client_ext, "EGL_MESA_platform_surfaceless")) {
    ok = try_display(eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr),
                     "EGL surfaceless platform");
  }
  if (!ok) {
    std::string found;
    for (const std::string& t : tried) found += (found.empty() ? "" : "; ") + t;
    throw Error(fmt::format("no usable GPU context: {}; octrace needs OpenGL 4.3 core with compute shaders through EGL",
                            found.empty() ? "no EGL device or platform found" : found));
  }
  display_ = made.display;
  context_ = made.context;
  surface_ = made.surface;
  add_display_user(display_);
  try {
    info_ = query_gl_info();
  } catch (...) {
    eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroyContext(display_, context_);
    release_display(display_, true);
    throw;
  }
  if (debug) enable_gl_debug_output();
}

HeadlessContext::~HeadlessContext() {
  // Only a context that is current hands back to the one before it; another stays current.
  bool current = eglGetCurrentContext() == context_;
  if (current) eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  if (surface_) eglDestroySurface(display_, surface_);
  eglDestroyContext(display_, context_);
  release_display(display_, true);
  if (current && previous_context_ != EGL_NO_CONTEXT)  // fails harmlessly if that one is gone too
    eglMakeCurrent(previous_display_, previous_draw_, previous_read_, previous_context_);
}

}  // namespace ot::gpu
