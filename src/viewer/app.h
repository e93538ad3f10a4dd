// The viewer's application object (internal to src/viewer): owns the window, the
// renderer, the display pass and the ImGui context, and runs one frame at a time:
// input -> panel -> apply what changed -> trace within the frame budget -> draw.
// app.cpp holds the frame loop, app_input.cpp the mouse and keyboard; timer_ring.h times
// the tracing on the GPU, tile_plan.h sizes each frame's batches of tiles.
#pragma once
#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/error.h"
#include "render/renderer.h"
#include "scene/scene.h"
#include "viewer/display.h"
#include "viewer/frame_budget.h"
#include "viewer/gestures.h"
#include "viewer/panel.h"
#include "viewer/picking.h"
#include "viewer/timer_ring.h"
#include "viewer/view_state.h"
#include "viewer/viewer.h"
#include "viewer/window.h"

struct GLFWwindow;

namespace ot::viewer {

// Input as GLFW reported it, handled after ImGui's NewFrame so that ImGui's claim on the
// mouse and keyboard is current.
struct InputEvent {
  enum class Kind { Button, Move, Scroll, Key } kind;
  int button_or_key = 0;
  int action = 0;
  int mods = 0;
  vec2 position{0.0f};  // framebuffer pixels
  float scroll = 0.0f;
};

// Dear ImGui's context and its GLFW + OpenGL 3 backends.
class ImGuiSession {
public:
  explicit ImGuiSession(GLFWwindow* window);
  ~ImGuiSession();
  ImGuiSession(const ImGuiSession&) = delete;
  ImGuiSession& operator=(const ImGuiSession&) = delete;
};

class ViewerApp {
public:
  explicit ViewerApp(const ViewerOptions& options);
  ~ViewerApp();
  int run();

private:
  using Clock = std::chrono::steady_clock;
  double now() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }

  // app.cpp
  void frame(double dt);
  void apply_changes();
  void before_reset();
  void recover(const Error& e);
  void choose_resolution();
  void trace();
  void update_rates();
  void draw();
  DisplaySettings display_settings() const;  // what the display pass shows now
  bool refined() const;                      // the target spp reached, or every pixel converged
  void set_adaptive(const ViewState& s);
  void screenshot();
  void build_missing_stats();
  PanelInfo panel_info() const;
  bool interacting() const;
  void log(const std::string& line) const;

  // app_input.cpp (the GLFW callbacks, lambdas in install_callbacks, queue events)
  void install_callbacks();
  void queue(const InputEvent& e) { events_.push_back(e); }
  vec2 to_framebuffer(double x, double y) const;  // window coordinates to framebuffer pixels
  void handle_events();
  void handle_button(const InputEvent& e);
  void handle_drag(const DragStep& step);
  void handle_key(int key);
  void fly(double dt);
  Pick pick_at(vec2 position) const;
  void focus_at(vec2 position);
  void select_at(vec2 position);
  void reset_view();

  ViewerOptions options_;
  Scene scene_;
  std::unique_ptr<Window> window_;
  gpu::GlInfo gl_;
  std::unique_ptr<Renderer> renderer_;
  std::unique_ptr<Display> display_;
  std::unique_ptr<ImGuiSession> imgui_;

  ViewState shown_, wanted_;  // what the renderer shows, what the user asks for
  Camera home_;
  std::vector<bool> lights_, emissive_once_;
  std::optional<AccelStats> other_stats_[3];  // by AccelKind; the used one comes from the renderer
  float scene_size_ = 1.0f;                   // bounding box diagonal

  std::vector<InputEvent> events_;
  vec2 last_cursor_{0.0f};  // from the last motion event
  Gestures gestures_;
  struct Grab {
    std::uint32_t object = OT_NO_OBJECT;
    vec3 point{0.0f};  // where the press hit the object
    vec3 normal{0.0f, 0.0f, 1.0f};
    Transform start;
  } grab_;
  bool flying_ = false;
  bool panel_ = true;
  bool quit_ = false;
  bool screenshot_requested_ = false;
  bool reset_requested_ = false;

  FrameBudget budget_;
  int full_width_ = 0, full_height_ = 0;  // the framebuffer
  int divisor_ = 1;
  bool preview_start_ = true;  // until the first frame is measured
  int tile_ = 0;
  int tiles_done_ = 0;  // of the current pass
  int tiles_last_frame_ = 0;
  int dirty_begin_ = 0, dirty_end_ = 0;  // image rows traced since the last resolve
  double last_change_ = -1e9;            // when a change last reset the samples
  bool converged_logged_ = false;

  Clock::time_point start_ = Clock::now();
  double frame_ms_ = 0.0, wall_trace_ms_ = 0.0, longest_trace_ms_ = 0.0, longest_frame_ms_ = 0.0;
  double trace_seconds_total_ = 0.0;
  std::unique_ptr<TimerRing> timers_;  // the tracing's GPU time, where the driver's timer measures it
  double rate_time_ = 0.0, rate_trace_seconds_ = 0.0;
  std::uint64_t rate_hits_ = 0;
  double rays_per_second_ = 0.0;
  std::string message_;
  long frames_ = 0;
};

}  // namespace ot::viewer
