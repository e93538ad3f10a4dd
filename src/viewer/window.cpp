#include "viewer/window.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <fmt/format.h>

#include <cstdlib>

#include "core/error.h"

namespace ot::viewer {
namespace {

std::string g_glfw_error;  // the last message GLFW reported (GLFW calls back on this thread)

void on_glfw_error(int, const char* description) { g_glfw_error = description ? description : "unknown error"; }

std::string last_error() { return g_glfw_error.empty() ? "no reason given" : g_glfw_error; }

}  // namespace

Window::Window(const WindowOptions& o) {
  glfwSetErrorCallback(on_glfw_error);
  const char* display = std::getenv("DISPLAY");
  const char* wayland = std::getenv("WAYLAND_DISPLAY");
  if (!glfwInit()) {
    const bool none = (!display || !*display) && (!wayland || !*wayland);
    const std::string why = none ? "no display (neither DISPLAY nor WAYLAND_DISPLAY is set)"
                                 : fmt::format("the display cannot be opened ({})", last_error());
    throw Error(
        fmt::format("cannot open a window: {}; to render without a display use `octrace render SCENE.json "
                    "--out image.png`",
                    why));
  }
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 4);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  glfwWindowHint(GLFW_OPENGL_DEBUG_CONTEXT, o.debug_gl ? GLFW_TRUE : GLFW_FALSE);
  glfwWindowHint(GLFW_DEPTH_BITS, 0);
  glfwWindowHint(GLFW_STENCIL_BITS, 0);
  window_ = glfwCreateWindow(o.width, o.height, o.title.c_str(), nullptr, nullptr);
  if (!window_) {
    std::string why = last_error();
    glfwTerminate();
    throw Error(
        fmt::format("the display offers no OpenGL 4.3 core context for a window ({}); octrace view needs "
                    "OpenGL 4.3 with compute shaders (`octrace render` renders without a window)",
                    why));
  }
  glfwMakeContextCurrent(window_);
  glfwSwapInterval(0);  // frames are paced by the tracing budget, not by the display
}

Window::~Window() {
  glfwDestroyWindow(window_);
  glfwTerminate();
}

void Window::framebuffer_size(int& width, int& height) const { glfwGetFramebufferSize(window_, &width, &height); }

void Window::content_scale(float& x, float& y) const {
  int fw = 0, fh = 0, ww = 0, wh = 0;
  glfwGetFramebufferSize(window_, &fw, &fh);
  glfwGetWindowSize(window_, &ww, &wh);
  x = ww > 0 ? static_cast<float>(fw) / static_cast<float>(ww) : 1.0f;
  y = wh > 0 ? static_cast<float>(fh) / static_cast<float>(wh) : 1.0f;
}

}  // namespace ot::viewer
