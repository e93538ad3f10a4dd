// The viewer's window: GLFW with an OpenGL 4.3 core context made current. Without a
// display, or where the display's driver has no OpenGL 4.3, the constructor throws one
// ot::Error that says so and points to `octrace render`, which needs no window.
#pragma once
#include <string>

struct GLFWwindow;

namespace ot::viewer {

struct WindowOptions {
  int width = 600;
  int height = 600;
  std::string title = "octrace";
  bool debug_gl = false;
};

class Window {
public:
  explicit Window(const WindowOptions& options);
  ~Window();
  Window(const Window&) = delete;
  Window& operator=(const Window&) = delete;

  GLFWwindow* handle() const { return window_; }
  void framebuffer_size(int& width, int& height) const;
  // Framebuffer pixels per window coordinate (cursor positions come in the latter).
  void content_scale(float& x, float& y) const;

private:
  GLFWwindow* window_ = nullptr;
};

}  // namespace ot::viewer
