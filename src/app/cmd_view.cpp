// octrace view SCENE.json: the interactive viewer (see viewer/viewer.h).
#include <cmath>

#include "app/commands.h"
#include "app/options.h"
#include "core/error.h"
#include "viewer/viewer.h"

namespace ot::app {
namespace {

struct ViewFlags {
  viewer::ViewerOptions options;
  std::string accel = "octree", tonemap = "clamp";
  int width = 0, height = 0, spp = 0, max_depth = -1;
  long long seed = -1;
  bool no_preview = false;
  AccelFlags accel_flags;
};

}  // namespace

std::function<int()> add_view_command(CLI::App& c) {
  auto f = std::make_shared<ViewFlags>();
  c.add_option("scene", f->options.scene, "Scene file (JSON)")->required();
  c.add_option("--width", f->width, "Window width (default: the scene's image width)")
      ->check(CLI::Range(16, viewer::kMaxWindowSide));
  c.add_option("--height", f->height, "Window height (default: the scene's image height)")
      ->check(CLI::Range(16, viewer::kMaxWindowSide));
  c.add_option("--spp", f->spp, "Stop refining at this many samples per pixel (default: the scene's)")
      ->check(CLI::Range(1, 1 << 24));
  c.add_option("--max-depth", f->max_depth, "Most bounces after the camera ray")->check(CLI::Range(0, 1024));
  c.add_option("--seed", f->seed, "Random seed")->check(CLI::Range(0ll, 4294967295ll));
  c.add_option("--accel", f->accel, "Accelerator: none, octree or bvh (switch live in the panel)")
      ->capture_default_str();
  add_tone_flags(c, f->tonemap, f->options.exposure, "");
  c.add_option("--budget-ms", f->options.budget_ms,
               "Tracing per frame in milliseconds: lower keeps input snappier, higher converges faster")
      ->check(CLI::Range(1.0, 1000.0))
      ->capture_default_str();
  c.add_flag("--no-preview", f->no_preview, "Keep the full resolution while the view moves");
  c.add_option("--max-frames", f->options.max_frames, "Quit after this many frames (for scripted runs and tests)")
      ->check(CLI::Range(1, 1 << 30))
      ->group("Testing");
  c.add_flag("--verbose,-v", f->options.verbose,
             "Print one line per action on stdout (selection, moves, screenshots, resets)")
      ->group("Testing");
  c.add_flag("--debug-gl", f->options.debug_gl, "Report OpenGL errors through KHR_debug");
  add_accel_flags(c, f->accel_flags);
  c.footer(
      "Mouse: left drag orbits, middle drag pans, the wheel zooms, right drag looks around and WASD/QE fly while "
      "it is held (Shift: faster). A click selects the object under the cursor; dragging the selected object moves "
      "it (Shift: rotates, Ctrl: scales). Keys: P saves a PNG screenshot in the current folder, R resets the "
      "samples, Home or V resets the view, F1 hides the panel, Esc quits.");
  return [f] {
    viewer::ViewerOptions o = f->options;
    // CLI11's range checks let NaN through.
    o.tonemap = check_tone_flags(f->tonemap, o.exposure);
    if (!std::isfinite(o.budget_ms)) throw Error("--budget-ms", "must be a finite number of milliseconds");
    o.accel = parse_accel(f->accel);
    o.accel_params = f->accel_flags.params();
    o.preview = !f->no_preview;
    if (f->width > 0) o.width = f->width;
    if (f->height > 0) o.height = f->height;
    if (f->spp > 0) o.spp = f->spp;
    if (f->max_depth >= 0) o.max_depth = f->max_depth;
    if (f->seed >= 0) o.seed = static_cast<std::uint32_t>(f->seed);
    return viewer::run_viewer(o);
  };
}

}  // namespace ot::app
