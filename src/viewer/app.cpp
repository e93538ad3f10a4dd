#include "viewer/app.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <fmt/format.h>
#include <imgui.h>

#include <cstdio>
#include <limits>

#include "core/error.h"
#include "viewer/object_edit.h"
#include "viewer/screenshot.h"
#include "viewer/tile_plan.h"

namespace ot::viewer {
namespace {

constexpr double kSettleSeconds = 0.3;  // after the last change, the view counts as still

// Pixels in `count` tiles of the renderer's pass from tile `first`.
std::uint64_t tile_pixels(const Renderer& r, int first, int count) {
  std::uint64_t pixels = 0;
  for (int i = first; i < std::min(first + count, r.tiles_per_pass()); ++i) pixels += r.tile_pixel_count(i);
  return pixels;
}

}  // namespace

ImGuiSession::ImGuiSession(GLFWwindow* window) {
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;  // leave no imgui.ini in the user's folder
  ImGui::StyleColorsDark();
  ImGui_ImplGlfw_InitForOpenGL(window, false);  // the viewer forwards the callbacks
  ImGui_ImplOpenGL3_Init("#version 430 core");
}

ImGuiSession::~ImGuiSession() {
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
}

ViewerApp::ViewerApp(const ViewerOptions& o)
    : options_(o), budget_(BudgetSettings{o.budget_ms / 1000.0, 0.6 * o.budget_ms / 1000.0, 32, 8, 256}) {
  scene_ = load_scene(o.scene);
  if (o.max_depth) scene_.render.max_depth = *o.max_depth;
  if (o.spp) scene_.render.spp = *o.spp;
  if (o.seed) scene_.render.seed = *o.seed;
  if (scene_.objects.empty()) {
    warn(fmt::format("{}: the scene has no objects; the view shows only the background", o.scene.string()));
  }
  WindowOptions wo;
  wo.width = o.width.value_or(scene_.render.width);
  wo.height = o.height.value_or(scene_.render.height);
  if (wo.width > kMaxWindowSide || wo.height > kMaxWindowSide) {
    throw Error(o.scene.string(),
                fmt::format("render.width x render.height: a window of {}x{} is too large (at most {} "
                            "a side; --width and --height choose another)",
                            wo.width, wo.height, kMaxWindowSide));
  }
  wo.title = "octrace view: " + o.scene.filename().string();
  wo.debug_gl = o.debug_gl;
  window_ = std::make_unique<Window>(wo);
  gl_ = gpu::query_gl_info();
  if (o.debug_gl) gpu::enable_gl_debug_output();
  window_->framebuffer_size(full_width_, full_height_);
  scene_.render.width = std::max(1, full_width_);
  scene_.render.height = std::max(1, full_height_);

  RendererOptions ro;
  ro.accel = o.accel;
  ro.accel_params = o.accel_params;
  ro.tile = budget_.settings().first_tile;
  tile_ = ro.tile;
  renderer_ = std::make_unique<Renderer>(gl_, scene_, ro);
  if (renderer_->gpu_scene().degenerate > 0) {
    warn(fmt::format("{}: skipped {} degenerate triangles (zero area, NaN or infinite)", o.scene.string(),
                     renderer_->gpu_scene().degenerate));
  }
  renderer_->enable_object_ids(true);
  renderer_->prepare();
  display_ = std::make_unique<Display>(gl_);
  imgui_ = std::make_unique<ImGuiSession>(window_->handle());
  install_callbacks();

  shown_ = initial_state(scene_, o.accel);
  shown_.tonemap = o.tonemap;
  shown_.exposure = o.exposure;
  if (shown_.noise_threshold > 0.0f) set_adaptive(shown_);
  wanted_ = shown_;
  home_ = scene_.camera;
  emissive_once_.resize(scene_.materials.size());
  for (std::size_t m = 0; m < scene_.materials.size(); ++m) emissive_once_[m] = scene_.materials[m].emissive();
  lights_.resize(scene_.objects.size());
  for (std::size_t i = 0; i < scene_.objects.size(); ++i) lights_[i] = is_light(scene_, scene_.materials, i);
  const Aabb bounds = scene_.bounds();
  scene_size_ = bounds.empty() ? 1.0f : std::max(glm::length(bounds.extent()), 1e-6f);
  timers_ = std::make_unique<TimerRing>(!software_renderer(gl_.renderer));
  gpu::check_gl("viewer set-up");
  log(fmt::format("ready: {} x {}, {}, {}", full_width_, full_height_, accel_name(o.accel), gl_.renderer));
}

ViewerApp::~ViewerApp() = default;

void ViewerApp::log(const std::string& line) const {
  if (!options_.verbose) return;
  std::printf("view: %s\n", line.c_str());
  std::fflush(stdout);
}

bool ViewerApp::interacting() const { return gestures_.dragging() || flying_ || now() - last_change_ < kSettleSeconds; }

int ViewerApp::run() {
  double last = now();
  while (!quit_ && !glfwWindowShouldClose(window_->handle())) {
    // Idle (waiting for events) only once the full-resolution image has its samples.
    const bool busy = (full_width_ > 0 && (!refined() || divisor_ > 1)) || gestures_.active() || interacting() ||
                      screenshot_requested_ || reset_requested_;
    if (busy) {
      glfwPollEvents();
    } else {
      glfwWaitEventsTimeout(0.25);
    }
    const double t = now();
    frame(t - last);
    last = t;
    // The frame's own work, without the wait for events when idle.
    const double work_ms = (now() - t) * 1e3;
    frame_ms_ = frame_ms_ == 0.0 ? work_ms : frame_ms_ + 0.1 * (work_ms - frame_ms_);
    if (frames_ > 0) longest_frame_ms_ = std::max(longest_frame_ms_, work_ms);  // the first compiles ImGui's shaders
    ++frames_;
    if (options_.max_frames > 0 && frames_ >= options_.max_frames) break;
  }
  log(fmt::format("quit after {} frames at {} spp; longest tracing block {:.0f} ms, longest frame {:.0f} ms", frames_,
                  renderer_->samples(), longest_trace_ms_, longest_frame_ms_));
  return 0;
}

void ViewerApp::frame(double dt) {
  int fw = 0, fh = 0;
  window_->framebuffer_size(fw, fh);
  if (fw != full_width_ || fh != full_height_) {
    log(fmt::format("window {} x {}", fw, fh));
    last_change_ = now();  // a preview first, as after a move
  }
  full_width_ = fw;
  full_height_ = fh;
  ImGui_ImplOpenGL3_NewFrame();
  ImGui_ImplGlfw_NewFrame();
  ImGui::NewFrame();
  handle_events();
  fly(dt);
  PanelActions actions;
  if (panel_) actions = draw_panel(wanted_, scene_, panel_info(), lights_, emissive_once_);
  ImGui::Render();
  for (const std::string& e : actions.edits) log("panel: " + e);
  if (actions.reset_view) reset_view();
  if (actions.screenshot) screenshot_requested_ = true;
  if (full_width_ > 0 && full_height_ > 0) {
    apply_changes();
    if (actions.reset_accumulation || reset_requested_) {
      reset_requested_ = false;
      before_reset();
      renderer_->reset();
      tiles_done_ = 0;
      log("samples reset");
    }
    if (actions.accel_stats_open) build_missing_stats();
    choose_resolution();
    trace();
    timers_->read();
    update_rates();
    // A screenshot is of the full-size image: asked for while a moving view shows a
    // preview, it is taken once the image is back at full size with a sample.
    if (screenshot_requested_ && divisor_ == 1 && renderer_->samples() >= 1) screenshot();
  }
  draw();
}

void ViewerApp::recover(const Error& e) {
  // The brute-force kernel is the one that can exceed a software driver's loop budget on
  // a large scene; its samples are wrong, so go back to the octree and say why.
  if (renderer_->accel() != AccelKind::None) throw e;
  renderer_->set_accel(AccelKind::Octree);
  renderer_->prepare();
  display_->invalidate();
  tiles_done_ = 0;
  shown_.accel = AccelKind::Octree;
  if (wanted_.accel == AccelKind::None) wanted_.accel = AccelKind::Octree;  // a choice made since stays
  message_ = fmt::format("{}; switched back to the octree", e.what());
  log(message_);
}

void ViewerApp::before_reset() {
  if (renderer_->samples() >= 1) display_->keep(renderer_->accum_buffer(), renderer_->width(), renderer_->height());
  display_->invalidate();
}

void ViewerApp::apply_changes() {
  const StateChange c = compare(shown_, wanted_);
  if (!c.any()) return;
  if (c.resets()) {
    try {
      renderer_->counters();  // a loop-budget failure of the samples so far surfaces here
    } catch (const Error& e) {
      recover(e);
    }
    before_reset();
  }
  for (std::size_t i : c.moved) scene_.set_transform(i, wanted_.transforms[i]);
  for (std::size_t i : c.moved) renderer_->object_moved(i);
  if (!c.moved.empty()) {
    for (auto& s : other_stats_) s.reset();  // built for where the objects were
  }
  if (c.materials) {
    scene_.materials = wanted_.materials;
    renderer_->materials_changed();
    for (std::size_t m = 0; m < scene_.materials.size(); ++m) {
      if (scene_.materials[m].emissive()) emissive_once_[m] = true;
    }
    for (std::size_t i = 0; i < scene_.objects.size(); ++i) {
      if (is_light(scene_, scene_.materials, i)) lights_[i] = true;
    }
  }
  if (c.environment) renderer_->set_environment(wanted_.env_intensity, wanted_.env_rotate_deg);
  if (c.camera) {
    scene_.camera = wanted_.camera;
    scene_.background = wanted_.background;
    renderer_->camera_changed();
  }
  if (c.max_depth) renderer_->set_max_depth(wanted_.max_depth);
  if (c.adaptive) set_adaptive(wanted_);
  if (c.accel) {
    renderer_->set_accel(wanted_.accel);
    log(fmt::format("accelerator {}", accel_name(wanted_.accel)));
  }
  // Compile a new kernel variant now, not inside a timed frame.
  if (c.accel || !c.moved.empty()) renderer_->prepare();
  if (c.resets()) {
    tiles_done_ = 0;
    last_change_ = now();
  }
  shown_ = wanted_;
}

void ViewerApp::choose_resolution() {
  int d = 1;
  // The first measured frame says whether a whole pass fits a frame; if not, start with a
  // preview too.
  const bool starting = preview_start_ && budget_.measured();
  if (budget_.measured()) preview_start_ = false;
  if (options_.preview && (interacting() || starting)) {
    d = budget_.preview_divisor(full_width_, full_height_, divisor_);
  } else if (options_.preview && divisor_ > 1) {
    d = renderer_->samples() >= 1 ? FrameBudget::refine_divisor(divisor_) : divisor_;
  }
  const int w = (full_width_ + d - 1) / d, h = (full_height_ + d - 1) / d;
  if (w != renderer_->width() || h != renderer_->height()) {
    before_reset();
    renderer_->set_image_size(w, h);
    tiles_done_ = 0;
  }
  divisor_ = d;
}

void ViewerApp::trace() {
  tiles_last_frame_ = 0;
  if (refined()) {
    if (!converged_logged_ && divisor_ == 1) {
      log(fmt::format("converged at {} spp", renderer_->samples()));
      converged_logged_ = true;
    }
    return;
  }
  converged_logged_ = false;
  FrameTiles this_frame{budget_.frame_pixels(), budget_.settings().frame_seconds};
  timers_->begin();
  const double t0 = now();
  try {
    for (;;) {
      if (tiles_done_ == 0) {
        const int t = budget_.next_tile(tile_);
        if (t != tile_) renderer_->set_tile(t);
        tile_ = t;
      }
      const int n = next_tile_batch(this_frame, tile_, renderer_->tiles_per_pass() - tiles_done_, now() - t0);
      if (n == 0) break;
      this_frame.pixels += tile_pixels(*renderer_, tiles_done_, n);
      // The rows these tiles cover need resolving.
      const Renderer::TileRect first = renderer_->tile_rect(tiles_done_);
      const Renderer::TileRect last = renderer_->tile_rect(std::min(tiles_done_ + n, renderer_->tiles_per_pass()) - 1);
      dirty_begin_ = std::min(dirty_begin_, first.y);
      dirty_end_ = std::max(dirty_end_, last.y + last.height);
      const bool done = renderer_->render_tiles(n);
      this_frame.tiles += n;
      tiles_done_ += n;
      if (done) {
        tiles_done_ = 0;
        // While the view moves, one pass shows it; more would refine a view about to change.
        if (refined() || interacting()) break;
      }
      if (this_frame.allowed == 0) break;
    }
  } catch (const Error& e) {
    recover(e);
  }
  glFinish();
  timers_->end();
  const double seconds = now() - t0;
  budget_.record(this_frame.pixels, seconds);
  trace_seconds_total_ += seconds;
  wall_trace_ms_ = seconds * 1e3;
  longest_trace_ms_ = std::max(longest_trace_ms_, wall_trace_ms_);
  tiles_last_frame_ = this_frame.tiles;
}

void ViewerApp::update_rates() {
  if (now() - rate_time_ < 0.5) return;
  RenderCounters c;
  try {
    c = renderer_->counters();
  } catch (const Error& e) {
    recover(e);
    return;
  }
  const double traced = trace_seconds_total_ - rate_trace_seconds_;
  if (traced > 0.0 && c.rays_hit >= rate_hits_) {
    rays_per_second_ = static_cast<double>(c.rays_hit - rate_hits_) / traced;
  }
  rate_time_ = now();
  rate_trace_seconds_ = trace_seconds_total_;
  rate_hits_ = c.rays_hit;
}

bool ViewerApp::refined() const { return renderer_->samples() >= wanted_.target_spp || renderer_->all_converged(); }

// Adaptive sampling at the state's threshold (0: off), from the scene's minimum (at most
// the target) or else Cycles' default.
void ViewerApp::set_adaptive(const ViewState& s) {
  const int target = std::max(s.target_spp, 1);
  renderer_->set_adaptive(adaptive_settings(s.noise_threshold, std::min(scene_.render.min_spp, target), target,
                                            "noise threshold", "minimum spp"));
}

DisplaySettings ViewerApp::display_settings() const {
  // The spp view shows red at the most samples a pixel holds now (one more mid-pass).
  const int most = renderer_->samples() + (renderer_->next_tile() > 0 ? 1 : 0);
  return DisplaySettings{wanted_.tonemap, wanted_.exposure, wanted_.selected, wanted_.spp_view, std::max(most, 1)};
}

void ViewerApp::draw() {
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glViewport(0, 0, std::max(full_width_, 0), std::max(full_height_, 0));
  glClearColor(0.0f, 0.0f, 0.0f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  if (full_width_ > 0 && full_height_ > 0) {
    display_->resolve(renderer_->accum_buffer(), renderer_->object_id_buffer(), renderer_->width(), renderer_->height(),
                      dirty_begin_, dirty_end_, display_settings());
    dirty_begin_ = std::numeric_limits<int>::max();
    dirty_end_ = 0;
    display_->present(Viewport{0, 0, full_width_, full_height_});
  }
  if (panel_) ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
  glfwSwapBuffers(window_->handle());
  if (options_.debug_gl) gpu::check_gl("the viewer's frame");
}

void ViewerApp::screenshot() {
  screenshot_requested_ = false;
  try {
    const Image image = renderer_->image();
    const std::filesystem::path file = save_screenshot(image, wanted_.tonemap, wanted_.exposure);
    message_ =
        fmt::format("saved {} ({} x {}, {} spp)", file.string(), image.width, image.height, renderer_->samples());
  } catch (const Error& e) {
    message_ = fmt::format("no screenshot: {}", e.what());
  }
  log(message_);
}

void ViewerApp::build_missing_stats() {
  if (interacting() || gestures_.active()) return;
  for (AccelKind kind : {AccelKind::Octree, AccelKind::Bvh}) {
    auto& s = other_stats_[static_cast<int>(kind)];
    if (kind != renderer_->accel() && !s) s = build_accel(kind, renderer_->gpu_scene(), options_.accel_params).stats;
  }
}

PanelInfo ViewerApp::panel_info() const {
  PanelInfo p;
  p.title = fmt::format("octrace: {}", options_.scene.filename().string());
  p.renderer = gl_.renderer;
  p.samples = renderer_->samples();
  p.converged = refined() && divisor_ == 1;
  p.width = renderer_->width();
  p.height = renderer_->height();
  p.full_width = full_width_;
  p.full_height = full_height_;
  p.divisor = divisor_;
  p.tile = tile_;
  p.tiles_per_frame = tiles_last_frame_;
  p.frame_ms = frame_ms_;
  p.gpu_timer = timers_->enabled();
  p.trace_ms = timers_->enabled() ? timers_->last_ms() : wall_trace_ms_;
  p.rays_per_second = rays_per_second_;
  p.triangles = renderer_->gpu_scene().triangles.size();
  p.spheres = renderer_->gpu_scene().spheres.size();
  p.lights = static_cast<std::size_t>(std::count(lights_.begin(), lights_.end(), true));
  auto stats = [&](AccelKind kind) -> std::optional<AccelStats> {
    if (renderer_->accel() == kind) return renderer_->accel_stats();
    return other_stats_[static_cast<int>(kind)];
  };
  p.octree = stats(AccelKind::Octree);
  p.bvh = stats(AccelKind::Bvh);
  p.message = message_;
  p.edit_speed = scene_size_ * 0.002f;
  return p;
}

int run_viewer(const ViewerOptions& options) {
  ViewerApp app(options);
  return app.run();
}

}  // namespace ot::viewer
