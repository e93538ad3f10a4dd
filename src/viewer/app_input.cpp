// The viewer's mouse and keyboard: GLFW callbacks queue events (after handing them to
// ImGui's backend); each frame handles the queue once ImGui knows whether it wants them.
#include <fmt/format.h>

#include "viewer/app.h"
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <imgui.h>

#include "viewer/object_edit.h"
#include "viewer/orbit_camera.h"

namespace ot::viewer {
namespace {

static_assert(kButtonLeft == GLFW_MOUSE_BUTTON_LEFT && kButtonRight == GLFW_MOUSE_BUTTON_RIGHT &&
              kButtonMiddle == GLFW_MOUSE_BUTTON_MIDDLE);
static_assert(kModShift == GLFW_MOD_SHIFT && kModControl == GLFW_MOD_CONTROL);

constexpr float kRotateDegreesPerPixel = 0.5f;
constexpr float kScalePerPixel = 0.01f;  // exponent per pixel dragged upwards
constexpr float kFlyFraction = 0.3f;     // of the scene's size per second

ViewerApp& app_of(GLFWwindow* window) { return *static_cast<ViewerApp*>(glfwGetWindowUserPointer(window)); }

}  // namespace

vec2 ViewerApp::to_framebuffer(double x, double y) const {
  float sx = 1.0f, sy = 1.0f;
  window_->content_scale(sx, sy);
  return vec2(static_cast<float>(x) * sx, static_cast<float>(y) * sy);
}

void ViewerApp::install_callbacks() {
  GLFWwindow* w = window_->handle();
  glfwSetWindowUserPointer(w, this);
  double cx = 0.0, cy = 0.0;
  glfwGetCursorPos(w, &cx, &cy);
  last_cursor_ = to_framebuffer(cx, cy);
  glfwSetMouseButtonCallback(w, [](GLFWwindow* win, int button, int action, int mods) {
    ImGui_ImplGlfw_MouseButtonCallback(win, button, action, mods);
    ViewerApp& app = app_of(win);
    app.queue({InputEvent::Kind::Button, button, action, mods, app.last_cursor_, 0.0f});
  });
  // Positions come from the motion events, in order: asking for the pointer now would
  // give where it is after all the queued events (a fast click-drag-release).
  glfwSetCursorPosCallback(w, [](GLFWwindow* win, double x, double y) {
    ViewerApp& app = app_of(win);
    app.last_cursor_ = app.to_framebuffer(x, y);
    app.queue({InputEvent::Kind::Move, 0, 0, 0, app.last_cursor_, 0.0f});
  });
  glfwSetScrollCallback(w, [](GLFWwindow* win, double dx, double dy) {
    ImGui_ImplGlfw_ScrollCallback(win, dx, dy);
    app_of(win).queue({InputEvent::Kind::Scroll, 0, 0, 0, vec2(0.0f), static_cast<float>(dy)});
  });
  glfwSetKeyCallback(w, [](GLFWwindow* win, int key, int scancode, int action, int mods) {
    ImGui_ImplGlfw_KeyCallback(win, key, scancode, action, mods);
    app_of(win).queue({InputEvent::Kind::Key, key, action, mods, vec2(0.0f), 0.0f});
  });
  glfwSetCharCallback(w, ImGui_ImplGlfw_CharCallback);
  glfwSetWindowFocusCallback(w, ImGui_ImplGlfw_WindowFocusCallback);
  glfwSetCursorEnterCallback(w, ImGui_ImplGlfw_CursorEnterCallback);
}

void ViewerApp::handle_events() {
  const ImGuiIO& io = ImGui::GetIO();
  std::vector<InputEvent> events;
  events.swap(events_);
  for (const InputEvent& e : events) {
    switch (e.kind) {
      case InputEvent::Kind::Button:
        handle_button(e);
        break;
      case InputEvent::Kind::Move:
        handle_drag(gestures_.move(e.position));
        break;
      case InputEvent::Kind::Scroll:
        if (!io.WantCaptureMouse && e.scroll != 0.0f) {
          OrbitCamera cam = OrbitCamera::from(wanted_.camera);
          cam.dolly(e.scroll, scene_size_ * 1e-4f);
          wanted_.camera = cam.camera();
        }
        break;
      case InputEvent::Kind::Key:
        if (e.action == GLFW_PRESS && !io.WantCaptureKeyboard) handle_key(e.button_or_key);
        break;
    }
  }
}

Pick ViewerApp::pick_at(vec2 position) const {
  // The scene's camera is the one on screen; the tracer walks the accelerator the GPU uses.
  const CpuTracer tracer(renderer_->gpu_scene(), renderer_->accel_data());
  return pick(tracer, renderer_->gpu_scene(),
              pixel_ray(scene_, renderer_->gpu_scene(), full_width_, full_height_, position));
}

void ViewerApp::select_at(vec2 position) {
  const Pick p = pick_at(position);
  wanted_.selected = p.hit() ? p.object : OT_NO_OBJECT;
  if (p.hit()) {
    log(fmt::format("selected {} at ({:.0f}, {:.0f})", object_label(scene_, p.object), position.x, position.y));
  } else {
    log(fmt::format("nothing at ({:.0f}, {:.0f}); selection cleared", position.x, position.y));
  }
}

// Click-to-focus (F): the thin lens's focal plane through the point under the cursor.
void ViewerApp::focus_at(vec2 position) {
  const Pick p = pick_at(position);
  if (!p.hit()) {
    log("nothing under the cursor to focus on");
    return;
  }
  const Camera& cam = wanted_.camera;
  const float distance = glm::dot(p.point - cam.position, glm::normalize(cam.look_at - cam.position));
  if (!(distance > 0.0f)) return;
  wanted_.camera.focus_distance = distance;
  log(fmt::format("focus at {:.4g} on {}", distance, object_label(scene_, p.object)));
}

void ViewerApp::handle_button(const InputEvent& e) {
  const int button = e.button_or_key;
  if (e.action == GLFW_PRESS) {
    if (ImGui::GetIO().WantCaptureMouse) return;
    bool on_selected = false;
    if (button == kButtonLeft && wanted_.selected != OT_NO_OBJECT && !gestures_.active()) {
      const Pick p = pick_at(e.position);
      if (p.object == wanted_.selected) {
        on_selected = true;
        grab_ = {p.object, p.point, OrbitCamera::from(scene_.camera).forward(), wanted_.transforms[p.object]};
      }
    }
    gestures_.press(button, e.mods, e.position, on_selected);
    return;
  }
  if (e.action != GLFW_RELEASE || button != gestures_.button()) return;
  const Drag mode = gestures_.mode();
  const bool dragged = gestures_.dragging();
  const vec2 at = gestures_.press_position();
  if (gestures_.release(button)) select_at(at);
  if (dragged && (mode == Drag::Move || mode == Drag::Rotate || mode == Drag::Scale)) {
    const Transform& t = wanted_.transforms[grab_.object];
    log(
        fmt::format("moved {}: translate [{:.4g}, {:.4g}, {:.4g}] rotate [{:.4g}, {:.4g}, {:.4g}] scale [{:.4g}, "
                    "{:.4g}, {:.4g}]",
                    object_label(scene_, grab_.object), t.translate.x, t.translate.y, t.translate.z, t.rotate_deg.x,
                    t.rotate_deg.y, t.rotate_deg.z, t.scale.x, t.scale.y, t.scale.z));
  }
  if (dragged && mode != Drag::Move && mode != Drag::Rotate && mode != Drag::Scale) log("camera moved");
}

void ViewerApp::handle_drag(const DragStep& step) {
  OrbitCamera cam = OrbitCamera::from(wanted_.camera);
  switch (step.mode) {
    case Drag::None:
      return;
    case Drag::Orbit:
      cam.orbit(step.delta);
      break;
    case Drag::Pan:
      cam.pan(step.delta, static_cast<float>(full_height_));
      break;
    case Drag::Look:
      cam.look(step.delta);
      break;
    case Drag::Move: {
      // The grabbed point follows the cursor in the plane facing the camera.
      const gpu::RayQuery ray = pixel_ray(scene_, renderer_->gpu_scene(), full_width_, full_height_, step.position);
      if (const auto hit = hit_plane(ray, grab_.point, grab_.normal)) {
        Transform t = grab_.start;
        t.translate += *hit - grab_.point;
        wanted_.transforms[grab_.object] = t;
      }
      return;
    }
    case Drag::Rotate: {
      Transform t = grab_.start;
      t.rotate_deg += vec3(step.total.y, step.total.x, 0.0f) * kRotateDegreesPerPixel;
      wanted_.transforms[grab_.object] = keep_point(grab_.start, t, local_center(scene_.objects[grab_.object]));
      return;
    }
    case Drag::Scale: {
      Transform t = grab_.start;
      t.scale = clamp_scale(t.scale * std::exp(-step.total.y * kScalePerPixel), grab_.start.scale);
      wanted_.transforms[grab_.object] = keep_point(grab_.start, t, local_center(scene_.objects[grab_.object]));
      return;
    }
  }
  wanted_.camera = cam.camera();
}

void ViewerApp::handle_key(int key) {
  switch (key) {
    case GLFW_KEY_ESCAPE:
      quit_ = true;
      break;
    case GLFW_KEY_P:
      screenshot_requested_ = true;
      break;
    case GLFW_KEY_R:
      reset_requested_ = true;
      break;
    case GLFW_KEY_F:
      focus_at(last_cursor_);
      break;
    case GLFW_KEY_F1:
      panel_ = !panel_;
      log(panel_ ? "panel shown" : "panel hidden");
      break;
    case GLFW_KEY_HOME:
    case GLFW_KEY_V:
      reset_view();
      break;
    default:
      break;
  }
}

void ViewerApp::fly(double dt) {
  flying_ = false;
  if (!gestures_.active() || gestures_.button() != kButtonRight || ImGui::GetIO().WantCaptureKeyboard) return;
  GLFWwindow* w = window_->handle();
  auto down = [w](int key) { return glfwGetKey(w, key) == GLFW_PRESS ? 1.0f : 0.0f; };
  const vec3 direction(down(GLFW_KEY_D) - down(GLFW_KEY_A), down(GLFW_KEY_E) - down(GLFW_KEY_Q),
                       down(GLFW_KEY_W) - down(GLFW_KEY_S));
  if (direction == vec3(0.0f)) return;
  const float fast = down(GLFW_KEY_LEFT_SHIFT) + down(GLFW_KEY_RIGHT_SHIFT) > 0.0f ? 4.0f : 1.0f;
  OrbitCamera cam = OrbitCamera::from(wanted_.camera);
  cam.fly(glm::normalize(direction), scene_size_ * kFlyFraction * fast * static_cast<float>(std::min(dt, 0.1)));
  wanted_.camera = cam.camera();
  flying_ = true;
}

void ViewerApp::reset_view() {
  wanted_.camera = home_;
  log("view reset");
}

}  // namespace ot::viewer
