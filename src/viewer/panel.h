// The viewer's Dear ImGui panel: what the renderer is doing (samples, frame and tracing
// time, rays per second, scene size, both accelerators' statistics) and every setting the
// user may change, edited in place in the wanted ViewState; the viewer compares that with
// what it shows and applies the difference (view_state.h).
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "accel/accel.h"
#include "scene/scene.h"
#include "viewer/view_state.h"

namespace ot::viewer {

struct PanelInfo {
  std::string title;     // scene file
  std::string renderer;  // GL_RENDERER
  int samples = 0;
  bool converged = false;
  int width = 0, height = 0;  // the image traced now
  int full_width = 0, full_height = 0;
  int divisor = 1;  // > 1: lower resolution while moving
  int tile = 0;
  int tiles_per_frame = 0;
  double frame_ms = 0.0;
  double trace_ms = 0.0;
  bool gpu_timer = false;  // trace_ms from GL timer queries (else wall clock)
  double rays_per_second = 0.0;
  std::size_t triangles = 0, spheres = 0, lights = 0;
  std::optional<AccelStats> octree, bvh;  // nullopt: not built for the scene as it is now
  std::string message;                    // last screenshot, or what went wrong
  float edit_speed = 0.01f;               // drag speed of positions, world units per pixel
};

struct PanelActions {
  bool reset_view = false;
  bool reset_accumulation = false;
  bool screenshot = false;
  bool accel_stats_open = false;   // the statistics section is open (build what is missing)
  std::vector<std::string> edits;  // finished edits of materials, the environment and the lens, for the log
};

// `lights[i]`: whether object i is listed as a light; `emissive_once[m]`: whether material
// m emitted at any time (its emission stays editable at zero).
PanelActions draw_panel(ViewState& wanted, const Scene& scene, const PanelInfo& info, const std::vector<bool>& lights,
                        const std::vector<bool>& emissive_once);

}  // namespace ot::viewer
