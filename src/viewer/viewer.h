// octrace view: the interactive viewer. A GLFW window shows the path tracer refining the
// scene progressively; a Dear ImGui panel shows what it does and edits the scene; mouse
// and keys move the camera and the objects (see panel.cpp's controls, or README).
#pragma once
#include <cstdint>
#include <filesystem>
#include <optional>

#include "accel/accel.h"
#include "image/image.h"

namespace ot::viewer {

// The largest window side, from the scene or from --width / --height.
inline constexpr int kMaxWindowSide = 16384;

struct ViewerOptions {
  std::filesystem::path scene;
  std::optional<int> width, height;  // window size; default: the scene's image size
  std::optional<int> spp;            // target samples per pixel; default: the scene's
  std::optional<int> max_depth;
  std::optional<std::uint32_t> seed;
  AccelKind accel = AccelKind::Octree;
  AccelParams accel_params;
  ToneMap tonemap = ToneMap::Clamp;
  float exposure = 0.0f;
  double budget_ms = 30.0;  // tracing per frame
  bool preview = true;      // lower resolution while the view moves
  int max_frames = 0;       // quit after this many frames (0: when closed)
  bool verbose = false;     // one line on stdout per user action
  bool debug_gl = false;
};

// Runs until the window closes or Esc; returns the exit status. Throws ot::Error on bad
// input or when no window can be opened.
int run_viewer(const ViewerOptions& options);

}  // namespace ot::viewer
